"""The errors and autopilot commands through main(argv)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from flexdyn.app.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_errors_json_and_csv(capsys, tmp_path):
    csv = tmp_path / "t.csv"
    plot = tmp_path / "t.png"
    code, out, err = run(
        capsys, "errors", "--json", "--samples", "2000", "--csv", str(csv), "--plot", str(plot)
    )
    assert code == 0, err
    d = json.loads(out)
    assert len(d["groups"]) == 63 and len(d["independent_groups"]) == 24
    g = next(g for g in d["groups"] if g["slopes"] == ["psi11"])
    assert g["levels_percent"] == [-50, -40, -30, -20, -10, 10, 20, 30, 40, 50]
    row = g["levels_percent"].index(-10)
    assert g["display_error"][row][0] == pytest.approx(-0.01465, abs=1e-5)
    assert g["error_coefficients"][row][0] == pytest.approx(0.002179, abs=1e-6)
    assert d["max_display_error"] == pytest.approx(0.2349, abs=1e-4)
    assert d["worst_case"]["bound"] is None and d["worst_case"]["bounded"] is False  # JSON: null
    assert d["monte_carlo"]["samples"] == 2000
    assert csv.read_text().startswith("group,level_percent") and plot.stat().st_size > 1000


def test_errors_text_levels_and_options(capsys, booster, tmp_path):
    code, out, _ = run(
        capsys, "errors", "--levels", "-10:10:10", "--spread", "0.1", "--samples", "500"
    )
    assert code == 0
    assert "2 levels" in out and "0.0179" in out and "0.0362" in out
    mcsv = tmp_path / "m.csv"
    booster.modes.to_csv(mcsv)
    code, out, _ = run(
        capsys,
        "errors",
        str(mcsv),
        "--sensors",
        "19.3",
        "48.1",
        "69.7",
        "--nose",
        "103.3 m",
        "--levels",
        "-10,10",
        "--samples",
        "100",
        "--json",
    )
    assert code == 0 and json.loads(out)["nose_station_m"] == 103.3


@pytest.mark.parametrize(
    ("argv", "match"),
    [
        (["errors", "--levels", "a:b"], "--levels"),
        (["errors", "--levels", "0:0:1"], "non-zero level"),
        (["errors", "--spread", "1.5"], "--spread"),
        (["errors", "--sensors", "19.3", "19.3", "48.1"], "same station"),
        (["autopilot", "--slope-errors", "psi44=0.1"], "3 sensors and 2 modes"),
        (["autopilot", "--slope-errors", "psi11"], "cannot read slope error"),
        (["autopilot", "--gain", "-2"], "--gain"),
    ],
)
def test_user_errors(capsys, argv, match):
    code, out, err = run(capsys, *argv)
    assert code == 2 and match in err and err.count("\n") == 1 and out == ""


def test_autopilot_json(capsys, tmp_path):
    plot = tmp_path / "rl.svg"
    code, out, _ = run(capsys, "autopilot", "--json", "--plot", str(plot))
    assert code == 0
    d = json.loads(out)
    assert d["stable"] is True
    assert d["error_coefficients"] == pytest.approx([0.0, 0.0], abs=1e-15)
    poles = np.array([complex(*z) for z in d["closed_loop_poles"]])
    assert np.min(np.abs(poles - (-0.2362 + 0.7815j))) < 1e-3
    assert d["margins"]["gain_margin"] == pytest.approx(82.4, abs=0.2)
    assert d["margins"]["phase_margin_deg"] == pytest.approx(30.75, abs=0.05)
    assert plot.read_text().lstrip().startswith("<?xml")


def test_autopilot_slope_errors_and_gain(capsys):
    """psi11 and psi12 20 % high: a < 0 in both modes; mode 1 is at the edge (theory §11.5);
    at 30 % it is unstable at nominal gain."""
    code, out, _ = run(capsys, "autopilot", "--slope-errors", "psi11=0.3,psi12=0.3", "--json")
    d = json.loads(out)
    assert code == 0 and d["stable"] is False
    assert d["error_coefficients"][0] < 0 and d["error_coefficients"][1] < 0
    code, out, _ = run(
        capsys, "autopilot", "--slope-errors", "psi11=-0.1,psi12=-0.1", "--gain", "10", "--json"
    )
    d = json.loads(out)
    assert d["stable"] is True and d["gain"] == 10.0
    code, out, _ = run(capsys, "autopilot", "--slope-errors", "psi11=0.1,psi12=0.1")
    assert code == 0 and "bending 1" in out and "unstable from gain" in out
