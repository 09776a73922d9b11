"""The command line through main(argv): output, JSON, exit codes, one-line errors."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from flexdyn import __version__
from flexdyn.app.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_blend_json_default(capsys):
    code, out, err = run(capsys, "blend", "--json")
    assert code == 0 and err == ""
    d = json.loads(out)
    assert d["stations"] == [19.3, 48.1, 69.7]
    assert d["weights"] == pytest.approx([0.416401, 0.223460, 0.360139], abs=1.5e-6)
    assert len(d["modal_rows"]) == 2 and len(d["modal_rows"][0]) == 3
    assert 34 < d["condition_number"] < 36


def test_blend_text_and_options(capsys, booster, tmp_path):
    code, out, _ = run(capsys, "blend", "--sensors", "19.3", "48.1", "69.7", "--kind", "rate")
    assert code == 0 and "rate sensors at 19.3 m" in out and "+0.416401" in out
    csv = tmp_path / "m.csv"
    booster.modes.to_csv(csv)
    code, out, _ = run(
        capsys, "blend", str(csv), "--sensors", "19.3", "69.7", "--modes", "1", "--json"
    )
    assert code == 0 and json.loads(out)["modes"] == ["mode 1"]
    code, out, _ = run(
        capsys,
        "blend",
        "--kind",
        "accel",
        "--x-cg",
        "40 m",
        "--json",
        "--sensors",
        "9.7",
        "31.3",
        "55.3",
        "84.1",
    )
    d = json.loads(out)
    assert code == 0 and d["kind"] == "accel" and d["x_cg_m"] == 40.0
    assert sum(d["weights"]) == pytest.approx(0.0, abs=1e-12)
    code, out, _ = run(capsys, "blend", "--quiet")
    assert code == 0 and out == ""


@pytest.mark.parametrize(
    ("argv", "match"),
    [
        (
            ["blend", "--sensors", "19.3", "48.1"],
            "too few sensors: 2 given; 2 bending mode(s) need at least 3",
        ),
        (["blend", "--sensors", "19.3", "48.1", "48.1"], "same station 48.1"),
        (["blend", "/nonexistent/v.toml"], "cannot read the vehicle file"),
        (["blend", "/nonexistent/m.csv"], "cannot read the mode table"),
        (
            ["blend", "--kind", "accel", "--sensors", "1", "2", "3", "4"],
            "needs the centre of gravity",
        ),
        (["blend", "--sensors", "500"], "--sensors 500 m: outside the mode table"),
        (["check", "/nonexistent.toml"], "cannot read"),
    ],
)
def test_user_errors_one_line_exit_2(capsys, argv, match):
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and match in err and "Traceback" not in err


def test_csv_without_sensors(capsys, booster, tmp_path):
    csv = tmp_path / "m.csv"
    booster.modes.to_csv(csv)
    code, _, err = run(capsys, "blend", str(csv))
    assert code == 2 and "give --sensors" in err


def test_check(capsys):
    code, out, _ = run(capsys, "check")
    assert code == 0 and "19.3" in out and "autopilot rate_ratio_s (s): 0.8025" in out
    code, out, _ = run(capsys, "check", "--json")
    d = json.loads(out)
    assert d["sensors"]["stations_m"] == [19.3, 48.1, 69.7]
    assert d["autopilot"]["force_coefficients"] == [26.355, 23.96]


def test_version_help_usage(capsys):
    code, out, _ = run(capsys, "--version")
    assert code == 0 and __version__ in out
    code, out, _ = run(capsys, "--help")
    assert code == 0 and "examples:" in out
    code, _, err = run(capsys, "blend", "--kind", "laser")
    assert code == 2 and "invalid choice" in err
    code, out, _ = run(capsys)
    assert code == 0 and "COMMAND" in out


def test_console_entry_points():
    """`python -m flexdyn` and the installed `flexdyn` script both run."""
    r = subprocess.run(
        [sys.executable, "-m", "flexdyn", "--version"], capture_output=True, text=True
    )
    assert r.returncode == 0 and __version__ in r.stdout
    exe = subprocess.run(
        [sys.executable, "-c", "import shutil,sys; print(shutil.which('flexdyn') or '')"],
        capture_output=True,
        text=True,
    ).stdout.strip()
    from pathlib import Path

    script = Path(sys.executable).with_name("flexdyn")
    target = str(script) if script.exists() else exe
    assert target, "the flexdyn console script is not installed"
    r = subprocess.run([target, "blend", "--json"], capture_output=True, text=True)
    assert r.returncode == 0 and json.loads(r.stdout)["weights"]
