"""Progress bars for long commands: shown only on a terminal, never in --json or --quiet runs."""

from __future__ import annotations

import sys
from collections.abc import Iterable, Iterator
from typing import TypeVar

__all__ = ["track"]

T = TypeVar("T")


def track(
    items: Iterable[T], *, description: str, total: int | None = None, enabled: bool = True
) -> Iterator[T]:
    """Iterate ``items``, drawing a rich progress bar on stderr when it is a terminal.

    Parameters
    ----------
    items : iterable
    description : str
        Label of the bar.
    total : int, optional
        Number of items, if ``items`` has no ``len``.
    enabled : bool
        False for ``--json`` / ``--quiet`` runs.
    """
    if not (enabled and sys.stdout.isatty() and sys.stderr.isatty()):
        yield from items
        return
    from rich.progress import track as rich_track

    yield from rich_track(items, description=description, total=total, transient=True)
