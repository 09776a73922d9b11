"""The report's scheduler: sections in parts, assembled in their order, failures kept (issue 30)."""

from __future__ import annotations

from typing import Any

import pytest

from flexdyn.app.report import schedule, sections
from flexdyn.app.report.sections.robust import robust_parts
from flexdyn.app.report.units import ReportUnits
from flexdyn.app.vehicle.load import load_vehicle
from flexdyn.control.launch.schedule import frozen_points


def _run(vehicles: list[Any], work: list[tuple[int, str]], workers: int = 1) -> dict[Any, Any]:
    return schedule.run_sections(
        vehicles, work, workers=workers, units=ReportUnits(), progress=lambda it, n: it
    )


def _split(monkeypatch: pytest.MonkeyPatch, parts: list[Any]) -> None:
    """A section "blending" computed in ``parts``, its builder their join."""

    def build(v: Any) -> str:
        return "|".join(p(v) for p in parts)

    monkeypatch.setitem(sections.SECTIONS, "blending", ("Blending", build))
    monkeypatch.setitem(
        sections.PARTS, "blending", (lambda v: parts, lambda v, xs: "|".join(xs), build)
    )


def test_parts_are_assembled_in_their_order_whatever_ran_first(monkeypatch):
    """The page holds the parts in their own order, joined as the builder joins them."""
    calls: list[str] = []

    def first(v: Any) -> str:
        calls.append("first")
        return "A"

    def second(v: Any) -> str:
        calls.append("second")
        return "B"

    _split(monkeypatch, [first, second])
    v = load_vehicle("booster")
    out = _run([v], [(0, "blending")])
    html, status = out[(0, "blending")]
    assert html == "<h2 id='blending'>Blending</h2>" + sections.SECTIONS["blending"][1](v)
    assert html.endswith("A|B") and status["ok"] and calls[:2] == ["first", "second"]


def test_a_failing_part_fails_its_section_only(monkeypatch):
    def bad(v: Any) -> str:
        raise RuntimeError("deliberate part failure")

    _split(monkeypatch, [lambda v: "A", bad])
    monkeypatch.setitem(sections.SECTIONS, "sweeps", ("Sweep", lambda v: "<p>kept</p>"))
    v = load_vehicle("booster")
    out = _run([v], [(0, "blending"), (0, "sweeps")])
    html, status = out[(0, "blending")]
    assert not status["ok"] and "deliberate part failure" in status["error"]
    assert "This analysis failed" in html and "deliberate part failure" in html
    assert out[(0, "sweeps")][1]["ok"] and out[(0, "sweeps")][0].endswith("<p>kept</p>")


def test_a_replaced_builder_is_run_not_the_split(monkeypatch):
    """A test (or a user) that replaces a section's builder gets that builder, never the
    registered parts of the one it replaced."""
    monkeypatch.setitem(sections.SECTIONS, "robust", ("Robust", lambda v: "<p>mine</p>"))
    v = load_vehicle("booster_flight")
    html, status = _run([v], [(0, "robust")])[(0, "robust")]
    assert status["ok"] and html.endswith("<p>mine</p>")


def test_the_robust_section_in_one_part_per_frozen_time():
    """The split follows the schedule: one margin per frozen time, as robust_across_flight."""
    v = load_vehicle("booster_flight")
    assert v.launch is not None
    parts = robust_parts(v)
    times = [p.time_s for p in frozen_points(v.launch.schedule)]
    assert times == [60.0, 80.0, 100.0] and [p.args for p in parts] == [(0,), (1,), (2,)]
    assert sections.PARTS["robust"][2] is sections.SECTIONS["robust"][1]
    assert sections.PARTS["attitude"][2] is sections.SECTIONS["attitude"][1]


def test_every_part_is_counted_longest_first():
    """The costs order the work: every analysis has a cost, the spacecraft the largest (the
    robust margin of the report's one real parameter is exact since issue 30's fourth pass:
    0.74 s of CPU for its three times and figure, against 3.75 s on the D-G search)."""
    assert set(schedule.COST) == set(sections.SECTIONS)
    assert max(schedule.COST, key=schedule.COST.__getitem__) == "spacecraft"


def test_the_workers_fork_only_from_a_single_threaded_process():
    """A fork copies the calling thread alone (a lock another thread holds stays held in
    the child): with a second thread running the workers are spawned."""
    import sys
    import threading

    if threading.active_count() != 1:  # a test runner with threads of its own
        assert schedule._context().get_start_method() == "spawn"
        return
    want = "fork" if sys.platform.startswith("linux") else "spawn"
    assert schedule._context().get_start_method() == want
    go = threading.Event()
    t = threading.Thread(target=go.wait)
    t.start()
    try:
        assert schedule._context().get_start_method() == "spawn"
    finally:
        go.set()
        t.join()
