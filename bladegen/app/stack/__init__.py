"""`bladegen stack`: stack.toml, sections interpolated over span, the lofted solid and its pictures."""
