"""The run pipeline and its outputs: case -> section -> points -> mesh -> solution, stage reuse, atomic writes, tables, pictures and summary.json."""
