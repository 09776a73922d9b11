"""Tables that remember which keys a reader asked for, so a misspelt key is an error.

A vehicle or study file is parsed into plain dicts; :func:`track` wraps every
table in a :class:`Tracked` dict that records each key read (and each key asked
for but absent). After reading, :func:`unread_keys` lists what the file holds that
no reader looked at: a misspelling (``damping_ratios``), a key of another type,
or one that does nothing. :func:`refuse_unread` turns the first into an
:class:`~flexdyn.exceptions.InputError` with a did-you-mean from the keys asked for.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterator
from typing import Any

from flexdyn.exceptions import InputError

__all__ = ["Tracked", "refuse_unread", "track", "unread_keys"]


class Tracked(dict[str, Any]):
    """A dict that records the keys read (``[]``, ``get``, ``in``) and those iterated over."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.read: set[str] = set()
        self.asked: set[str] = set()
        self.iterated = False

    def __getitem__(self, key: Any) -> Any:
        self.read.add(key)
        return super().__getitem__(key)

    def get(self, key: Any, default: Any = None) -> Any:
        self.asked.add(key)
        if key in self.keys():
            self.read.add(key)
        return super().get(key, default)

    def __contains__(self, key: object) -> bool:
        if isinstance(key, str):
            self.asked.add(key)
        return super().__contains__(key)

    def __iter__(self) -> Iterator[Any]:
        self.iterated = True  # a reader that walks the table validates every key itself
        return super().__iter__()

    def items(self) -> Any:
        self.iterated = True
        return super().items()


def track(obj: Any) -> Any:
    """The same document with every table (also inside arrays of tables) a :class:`Tracked`."""
    if isinstance(obj, dict):
        return Tracked({k: track(v) for k, v in obj.items()})
    if isinstance(obj, list):
        return [track(v) for v in obj]
    return obj


def unread_keys(obj: Any, path: str = "") -> list[tuple[str, str, list[str]]]:
    """``(table, key, suggestions)`` for every key no reader asked for."""
    out: list[tuple[str, str, list[str]]] = []
    if isinstance(obj, Tracked):
        if not obj.iterated:
            for key in dict.keys(obj):
                if key not in obj.read:
                    close = difflib.get_close_matches(key, sorted(obj.asked), n=1, cutoff=0.6)
                    out.append((path, key, close))
        for key, val in dict.items(obj):
            if key in obj.read or obj.iterated:
                out.extend(unread_keys(val, f"{path}.{key}" if path else key))
    elif isinstance(obj, list):
        for k, val in enumerate(obj):
            out.extend(unread_keys(val, f"{path}[{k}]"))
    return out


def refuse_unread(doc: Any, label: str) -> None:
    """Raise InputError for the first key of ``doc`` that no reader asked for."""
    bad = unread_keys(doc)
    if not bad:
        return
    table, key, close = bad[0]
    hint = f"; did you mean {close[0]!r}?" if close else ""
    more = f" ({len(bad) - 1} more unknown keys)" if len(bad) > 1 else ""
    where = f"[{table}] " if table else ""
    raise InputError(f"{label}: {where}{key}: unknown key{hint}{more}")
