"""Name -> implementation registries for the interchangeable pieces (fluxes, BCs, limiters...)."""

from __future__ import annotations

from collections.abc import Callable

from .errors import EulerInputError


class Registry:
    """A small mapping from a name to a callable; lookup errors list what is allowed."""

    def __init__(self, kind: str):
        self.kind = kind
        self._items: dict[str, Callable] = {}

    def register(self, name: str):
        """Decorator registering the decorated callable under ``name``."""

        def decorate(function: Callable) -> Callable:
            self._items[name] = function
            return function

        return decorate

    def get(self, name: str) -> Callable:
        if name not in self._items:
            raise EulerInputError(
                f"{self.kind} {name!r} is not known; allowed: {sorted(self._items)}"
            )
        return self._items[name]

    def names(self) -> list[str]:
        return sorted(self._items)
