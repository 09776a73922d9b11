"""Reading the user's text files at the boundary: one clear error for whatever the file is.

A missing or unreadable file, a directory, a binary or non-UTF-8 file, one too
large to be a vehicle or study file, malformed or absurdly nested TOML: each ends
in one :class:`~flexdyn.exceptions.InputError` naming the file.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
import tomllib
from pathlib import Path
from typing import Any

from flexdyn.exceptions import InputError

__all__ = ["MAX_TEXT_BYTES", "atomic_write_text", "parse_toml", "read_text"]

#: Largest input text file read (a vehicle or study file is a few kB; mode tables some MB).
MAX_TEXT_BYTES = 64 * 1024 * 1024


def read_text(path: Path, label: str, what: str) -> str:
    """The UTF-8 text of ``path``, or an InputError that says why not."""
    try:
        if path.is_dir():
            raise InputError(f"{label}: is a folder, not a {what}")
        size = path.stat().st_size
        if size > MAX_TEXT_BYTES:
            raise InputError(
                f"{label}: {size / 2**20:.0f} MiB is too large for a {what} "
                f"(at most {MAX_TEXT_BYTES // 2**20} MiB)"
            )
        data = path.read_bytes()
    except OSError as exc:
        raise InputError(f"{label}: cannot read the {what} ({exc.strerror or exc})") from exc
    if b"\x00" in data:
        raise InputError(f"{label}: is a binary file, not a {what}")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(
            f"{label}: not UTF-8 text (byte {exc.start}); save the {what} as UTF-8"
        ) from exc


def parse_toml(text: str, label: str) -> dict[str, Any]:
    """Parse TOML; a syntax error or a pathologically nested document is an InputError."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{label}: not valid TOML ({exc})") from exc
    except RecursionError as exc:
        raise InputError(f"{label}: TOML nested too deeply to be a flexdyn file") from exc


def atomic_write_text(path: str | Path, text: str, *, what: str = "file") -> Path:
    """Write ``text`` to ``path`` through a temporary file renamed into place.

    Whatever goes wrong (a folder at ``path``, a missing or read-only folder, a full
    disk) is one InputError, and no temporary file is left behind.
    """
    target = Path(path)
    if target.is_dir():
        raise InputError(f"{target}: is a folder; give a file name for the {what}")
    parent = target.parent if str(target.parent) else Path(".")
    tmp: str | None = None
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".part", dir=parent)
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.replace(tmp, target)
        tmp = None
    except OSError as exc:
        raise InputError(f"cannot write the {what} {target} ({exc.strerror or exc})") from exc
    finally:
        if tmp is not None:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
    return target
