"""The report's robust-stability section shows the library's numbers (issue 28, item 5)."""

from __future__ import annotations

import re

import pytest

from flexdyn import robust_across_flight
from flexdyn.app.html import fmt
from flexdyn.app.report.sections import SECTIONS
from flexdyn.app.report.sections.robust import (
    OPTIONS,
    SPECS,
    render,
    robust_combine,
    robust_parts,
    robust_section,
)
from flexdyn.app.vehicle.load import embedded_path, load_vehicle


def _rows(html: str) -> list[list[str]]:
    body = html.split("<tbody>", 1)[1].split("</tbody>", 1)[0]
    return [re.findall(r"<td>(.*?)</td>", tr) for tr in body.split("<tr>")[1:]]


def _check(html: str, report) -> None:  # type: ignore[no-untyped-def]
    rows = _rows(html)
    assert len(rows) == len(report.margins)
    for row, m in zip(rows, report.margins, strict=True):
        assert row[0] == fmt(m.time_s)
        assert row[1] == fmt(m.lower)
        assert row[2] == ("yes" if m.search.guaranteed else "NO")
        assert row[3] == (fmt(m.upper) if m.verified else "not verified")
        for k, val in m.destabilizing.items():
            assert f"{k} = {val:.5g}" in row[6]
    assert "<svg" in html


def test_section_renders_the_librarys_margin() -> None:
    v = load_vehicle(embedded_path("booster_flight"))
    assert "robust" in v.analyses and SECTIONS["robust"][1] is robust_section
    r = robust_across_flight(v.launch, SPECS, times_s=[80.0], **OPTIONS)
    m = r.margins[0]
    assert m.verified and m.lower <= m.upper  # the bracket holds on the embedded vehicle
    _check(render(r), r)


@pytest.mark.slow
def test_section_equals_the_library_at_every_time() -> None:
    v = load_vehicle(embedded_path("booster_flight"))
    r = robust_across_flight(v.launch, SPECS, **OPTIONS)
    assert [m.time_s for m in r.margins] == [60.0, 80.0, 100.0]
    _check(robust_section(v), r)


@pytest.mark.slow
def test_the_reports_parts_equal_the_section() -> None:
    """The margins computed one per process (the report's split) give the section's page."""
    v = load_vehicle(embedded_path("booster_flight"))
    split = robust_combine(v, [part(v) for part in robust_parts(v)])
    whole = robust_section(v)
    strip = re.compile(r"<svg.*?</svg>", re.S)
    assert strip.sub("", split) == strip.sub("", whole) and split.count("<svg") == 1
