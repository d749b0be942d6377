"""The case file as an editable document: values changed by key path, comments and layout kept.

A key path names one value of ``case.toml`` the way the page and the messages write it:
``suction.start_angle``, ``suction.nodes[1][0]`` (x of the second listed node),
``leading_edge.pressure.construction_point``. The document is held as a tomlkit document, so a
value written back keeps the file's comments, blank lines and key order; a trailing comment
keeps its column where the new value leaves room for it.
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import tomlkit
from tomlkit.items import Item

from bladegen.app.case import CASE_FILE
from bladegen.app.key_paths import Key
from bladegen.app.run.atomic import staged_outputs


def lookup(data: Any, key: Key, default: Any = None) -> Any:
    """The value at ``key`` in nested tables and lists, or ``default`` where it is absent."""
    for part in key:
        try:
            data = data[part]
        except (KeyError, IndexError, TypeError):
            return default
    return data


def with_value(data: dict, key: Key, value: Any) -> dict:
    """A deep copy of plain TOML ``data`` with ``key`` set to ``value`` (missing tables created)."""
    new = copy.deepcopy(data)
    container = new
    for part in key[:-1]:
        if isinstance(part, str) and part not in container:
            container[part] = {}
        container = container[part]
    container[key[-1]] = copy.deepcopy(value)
    return new


class CaseDocument:
    """The text of one case file, parsed by tomlkit and edited in place."""

    def __init__(self, text: str):
        self._doc = tomlkit.parse(text)

    @classmethod
    def read(cls, path: Path) -> CaseDocument:
        return cls(path.read_bytes().decode("utf-8-sig"))

    def data(self) -> dict:
        """The plain Python data (dicts, lists, numbers, strings), as tomllib would read it."""
        return self._doc.unwrap()

    def text(self) -> str:
        return tomlkit.dumps(self._doc)

    def set(self, key: Key, value: Any) -> None:
        """Write ``value`` at ``key`` (missing tables are added at the end of the file)."""
        container = self._doc
        for part in key[:-1]:
            if isinstance(part, str) and part not in container:
                container[part] = tomlkit.table()
            container = container[part]
        owner, name = self._key_value(key)
        before = len(owner[name].as_string()) if name in owner else None
        container[key[-1]] = copy.deepcopy(value)
        item = owner[name]
        if before is not None and isinstance(item, Item) and item.trivia.comment:
            width = len(item.trivia.comment_ws) - (len(item.as_string()) - before)
            item.trivia.comment_ws = " " * max(1, width)

    def delete(self, key: Key) -> None:
        """Remove ``key``, and the tables that this leaves empty."""
        containers = [self._doc]
        for part in key[:-1]:
            containers.append(containers[-1][part])
        del containers[-1][key[-1]]
        for parent, part, container in zip(containers[-2::-1], key[-2::-1], containers[:0:-1]):
            if container or not isinstance(part, str):
                break
            del parent[part]

    def _key_value(self, key: Key) -> tuple[Any, str]:
        """The table and the key of the line that holds ``key`` (the last named part)."""
        last = max(i for i, part in enumerate(key) if isinstance(part, str))
        owner = self._doc
        for part in key[:last]:
            owner = owner[part]
        return owner, key[last]

    def write(self, directory: Path) -> Path:
        """Write ``directory/case.toml`` atomically (through a staging directory there)."""
        with staged_outputs(directory) as stage:
            (stage / CASE_FILE).write_text(self.text(), encoding="utf-8")
        return directory / CASE_FILE
