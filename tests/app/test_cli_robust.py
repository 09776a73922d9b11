"""``flexdyn robust``: the JSON contract, one-line errors, and a property test of --uncertain."""

from __future__ import annotations

import contextlib
import io
import json

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from flexdyn.app.cli import main

FAST = ["--times", "80", "--max-points", "30", "--no-worst-case", "--json"]


def run(argv: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv)
    return code, out.getvalue(), err.getvalue()


def test_json_margin_and_verification():
    code, out, err = run(["robust", *FAST, "--uncertain", "flight.attitude_gain=0.6:0.9"])
    assert code == 0, err
    d = json.loads(out)
    t = d["times"][0]
    sm = t["stability_margin"]
    assert 0 < sm["lower"] <= sm["upper"]
    assert t["verification"]["verified"] is True
    assert (
        t["verification"]["max_real_pole_at_0.99"] < 0 <= t["verification"]["max_real_pole_at_1.01"]
    )
    assert t["destabilizing"]["flight.attitude_gain"]["unit"] == "1"
    assert t["repetitions"] == {"flight.attitude_gain": 1}


@pytest.mark.parametrize(
    ("arg", "named"),
    [
        ("flight.bogus=10%", "flight.bogus"),
        ("flight.attitude_gain=150%", "flight.attitude_gain"),
        ("flight.attitude_gain=abc", "flight.attitude_gain"),
        ("flight.center_of_pressure=3 kg:70 m", "flight.center_of_pressure"),
        ("flight.delay[2]=10%", "flight.delay"),
        ("flight.delay=1 kg:2 kg", "flight.delay"),
        ("flight.delay=20 ms:30 ms", "flight.delay"),
        ("flight.slosh[9].mass=10%", "slosh"),
        ("flight.slosh[1].length=10%", "slosh"),
    ],
)
def test_errors_are_one_line(arg, named):
    code, out, err = run(["robust", *FAST, "--uncertain", arg])
    assert code == 2 and out == ""
    assert len(err.strip().split("\n")) == 1 and named in err


KEYS = st.sampled_from(
    [
        "flight.attitude_gain",
        "flight.frequencies[1]",
        "flight.normal_force",
        "sensors.slopes[1]",
        "x",
    ]
)
VALUES = st.one_of(
    st.text(max_size=8),
    st.floats(allow_nan=True, allow_infinity=True).map(lambda x: f"{x}%"),
    st.tuples(st.floats(-1e7, 1e7), st.floats(-1e7, 1e7)).map(lambda t: f"{t[0]}:{t[1]}"),
)


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(key=KEYS, value=VALUES)
def test_property_any_uncertain_ends_in_result_or_one_line(key, value):
    arg = f"{key}={value}"
    code, out, err = run(["robust", *FAST, "--uncertain", arg])
    if code == 0:
        json.loads(out, parse_constant=lambda c: pytest.fail(f"{c} in JSON"))
        return
    assert code == 2, err
    lines = err.strip("\n").split("\n")
    assert len(lines) == 1 and "Traceback" not in err
    assert "--uncertain" in lines[0] or key in lines[0] or "robust" in lines[0]


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    option=st.sampled_from(["--blend", "--max-points", "--times"]),
    value=st.one_of(st.text(max_size=6), st.integers(-10, 100_000).map(str), st.just("off")),
)
def test_property_other_options_end_in_result_or_one_line(option, value):
    base = ["robust", "--json", "--no-worst-case", "--uncertain", "flight.attitude_gain=20%"]
    extra = [] if option == "--times" else ["--times", "80"]
    if option != "--max-points":
        extra += ["--max-points", "20"]
    code, out, err = run([*base, *extra, option, value])
    if code == 0:
        json.loads(out)
        return
    assert code == 2, err
    lines = err.strip("\n").split("\n")
    assert len(lines) == 1 and "Traceback" not in err


def test_plot_and_both_blends(tmp_path):
    target = tmp_path / "mu.png"
    code, out, err = run(
        [
            "robust",
            *FAST,
            "--blend",
            "both",
            "--uncertain",
            "flight.attitude_gain=20%",
            "--plot",
            str(target),
        ]
    )
    assert code == 0, err
    d = json.loads(out)
    assert d["blended"]["blend"] is True and d["single_gyro"]["blend"] is False
    assert target.stat().st_size > 1000


NEW_KEYS = st.sampled_from(
    ["flight.delay", "flight.slosh.mass", "flight.slosh[1].mass", "flight.slosh[2].mass",
     "flight.slosh[3].mass", "flight.slosh[1].length", "flight.delay[1]", "flight.slosh[].mass"]
)  # fmt: skip


@settings(max_examples=60, deadline=None)
@given(key=NEW_KEYS, value=VALUES)
def test_property_new_keys_resolve_or_one_line(key, value):
    """The delay and slosh keys (issue 28): any value read and resolved at 80 s ends in
    parameters or in one InputError line naming the input (the margin itself is the
    slow test's)."""
    from flexdyn.app.commands.robust import parse_uncertain
    from flexdyn.app.vehicle.load import embedded_path, load_vehicle
    from flexdyn.control.launch.schedule import frozen_points
    from flexdyn.control.robust.uncertain import resolve
    from flexdyn.exceptions import InputError

    if not _VEHICLE:
        _VEHICLE.append(load_vehicle(embedded_path("booster_flight")).launch)
    veh = _VEHICLE[0]
    pt = frozen_points(veh.schedule, [80.0])[0]
    try:
        params = resolve(veh, pt, parse_uncertain([f"{key}={value}"]))
    except InputError as exc:
        msg = str(exc)
        assert "\n" not in msg and ("--uncertain" in msg or key in msg)
        return
    for p in params:
        assert p.lower < p.nominal < p.upper and p.unit in ("s", "kg")
        assert p.max_scale() > 0


_VEHICLE: list = []


@settings(max_examples=4, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(key=NEW_KEYS, value=VALUES, certify=st.booleans())
@pytest.mark.fuzz
def test_property_new_keys_and_certify_gain_end_to_end(key, value, certify):
    argv = [
        "robust",
        "--json",
        "--times",
        "80",
        "--max-points",
        "20",
        "--uncertain",
        f"{key}={value}",
    ]
    code, out, err = run(argv + (["--certify-gain"] if certify else []))
    if code == 0:
        json.loads(out, parse_constant=lambda c: pytest.fail(f"{c} in JSON"))
        return
    assert code == 2, err
    assert len(err.strip("\n").split("\n")) == 1 and "Traceback" not in err


@pytest.mark.slow
def test_delay_and_worst_case_gain_end_to_end():
    """The delay's note and the worst-case gain's bounds in the JSON and the text."""
    argv = ["robust", "--times", "80", "--max-points", "20", "--uncertain",
            "flight.delay=9.9 ms:60 ms", "flight.attitude_gain=10%"]  # fmt: skip
    code, out, err = run([*argv, "--json"])
    assert code == 0, err
    d = json.loads(out)
    assert "covering set" in d["uncertainty_models"]["flight.delay"]
    t = d["times"][0]
    assert t["repetitions"] == {"flight.delay": 1, "flight.attitude_gain": 1}
    wc = t["worst_case_gain"]
    for name in ("theta", "delta"):
        assert wc["worst_found_peak"][name] <= wc["upper_bound"][name]
        assert wc["worst_found_check_relative"][name] < 1e-8
    code, out, err = run(argv)
    assert code == 0 and "covering set" in out and "worst found" in out and "upper" in out
