"""Errors raised by the Euler solver for bad input (all are ``ValueError`` subclasses)."""

from __future__ import annotations


class EulerInputError(ValueError):
    """Invalid flow conditions, settings or registry name; the message names field and value."""


class MeshError(EulerInputError):
    """The passage mesh given to the solver is inconsistent (message names the attribute)."""


class LinearSolverError(RuntimeError):
    """A sparse factorisation or solve failed (the message names the library's error)."""
