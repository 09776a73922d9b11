"""Small HTML builders for the report (escaped text, tables, inline SVG figures)."""

from __future__ import annotations

import html
from collections.abc import Iterable, Sequence

__all__ = ["esc", "figure", "note", "table"]


def esc(text: object) -> str:
    """HTML-escape any value's ``str``."""
    return html.escape(str(text))


def table(header: Sequence[str], rows: Iterable[Sequence[object]], *, caption: str = "") -> str:
    """An HTML table; floats are shown with 6 significant digits."""

    def cell(v: object) -> str:
        if isinstance(v, float):
            return f"{v:.6g}"
        return esc(v)

    head = "".join(f"<th>{esc(h)}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{cell(v)}</td>" for v in r) + "</tr>" for r in rows)
    cap = f"<caption>{esc(caption)}</caption>" if caption else ""
    return f'<table class="data">{cap}<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>'


def figure(svg: str, caption: str) -> str:
    """An inline SVG figure with its caption."""
    return f'<figure class="plot">{svg}<figcaption>{esc(caption)}</figcaption></figure>'


def note(text: str, *, kind: str = "note") -> str:
    """A highlighted paragraph (``kind``: note, warning, error)."""
    return f'<p class="{esc(kind)}">{esc(text)}</p>'
