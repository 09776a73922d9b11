"""``flexdyn import-modes`` and vehicle files that reference a Nastran run, through main(argv)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from flexdyn import ModalModel, import_nastran, load_vehicle
from flexdyn.app.cli import main
from flexdyn.app.vehicle.load import embedded_path

DATA = Path(__file__).resolve().parents[1] / "data" / "nastran"
OP2, F06 = DATA / "beam_modes_m1.op2", DATA / "beam_modes.f06"

#: The F06's eigenvalue table, CYCLES column (Hz), modes 1..10.
F06_HZ = [
    4.566603e02,
    4.566603e02,
    2.674588e03,
    2.674588e03,
    3.554923e03,
    4.507487e03,
    6.626104e03,
    6.626104e03,
    1.111159e04,
    1.111159e04,
]


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_import_modes_json_lists_the_ten_modes_with_the_f06_frequencies(capsys):
    code, out, err = run(capsys, "import-modes", OP2, "--json")
    assert code == 0, err
    d = json.loads(out)
    modes = d["modes"]
    assert [m["number"] for m in modes] == list(range(1, 11))
    np.testing.assert_allclose([m["frequency_hz"] for m in modes], F06_HZ, rtol=1e-6)
    assert all(m["rigid"] is False and m["generalized_mass"] > 0 for m in modes)
    assert list(modes[0])[:4] == ["number", "frequency_hz", "generalized_mass", "rigid"]


def test_import_modes_with_grids_writes_the_package_csv(capsys, tmp_path):
    csv = tmp_path / "rod.csv"
    code, out, err = run(
        capsys,
        "import-modes",
        F06,
        "--grids",
        "1:11",
        "--units",
        "in-lbf-s",
        "--json",
        "--out",
        csv,
    )
    assert code == 0, err
    d = json.loads(out)
    assert [k["number"] for k in d["kept"]] == [1, 3, 7, 9]
    # grid 1 is clamped (SPC1 123456 in the bulk data): its slope is a known zero
    assert d["slope_source"] == "rotations (R2); R2 constrained (slope 0) at grids 1"
    assert d["units"] == "in-lbf-s"
    assert [m["kind"] for m in d["modes"]][4:6] == ["torsion", "axial"]
    back = ModalModel.from_csv(csv)
    ref = import_nastran(F06, grids=range(1, 12), units="in-lbf-s").model
    np.testing.assert_array_equal(back.shapes, ref.shapes)
    np.testing.assert_array_equal(back.slopes, ref.slopes)
    code, out, _ = run(capsys, "import-modes", F06, "--grids", "1:11", "--units", "in-lbf-s")
    assert code == 0 and "slopes from rotations (R2)" in out and "total mass" in out
    assert "repeated frequency: modes 1-2" in out


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--grids", "1:11"], "--units is needed"),
        (["--out", "x.csv"], "--out needs --grids"),
        (["--grids", "1", "99", "--units", "si"], "grid 99"),
        (["--grids", "a", "--units", "si"], "'a' is not a grid id"),
        (["--grids", "1:11", "--units", "si", "--modes", "5"], None),  # torsion kept: allowed
        (["--grids", "1:11", "--units", "si", "--normalization", "station"], "reference_station"),
        (["--grids", "1:11", "--units", "si", "--mass-matrix", "nope.npy"], "nope.npy"),
    ],
)
def test_import_modes_errors_are_one_line(capsys, tmp_path, argv, message):
    code, _, err = run(capsys, "import-modes", F06, *argv)
    if message is None:
        assert code == 0, err
        return
    assert code == 2 and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert message in err, err


def test_a_vehicle_file_on_a_nastran_run_drives_every_analysis(capsys, tmp_path):
    """blend, errors, place, report on rod_nastran.toml; autopilot with an [autopilot] table added."""
    folder = tmp_path / "rod"
    shutil.copytree(DATA, folder)
    vehicle = folder / "rod_nastran.toml"
    v = load_vehicle(vehicle)
    assert v.nastran is not None and v.nastran.kept == (1, 3)
    ref = import_nastran(OP2, grids=range(1, 12), units="in-lbf-s", modes=[1, 3])
    np.testing.assert_array_equal(v.modes.shapes, ref.model.shapes)
    np.testing.assert_allclose(v.modes.damping_ratio, 0.01)
    for argv in (["blend"], ["errors", "--samples", "500"], ["place", "--top", "2"], ["check"]):
        code, out, err = run(capsys, argv[0], vehicle, *argv[1:], "--json")
        assert code == 0, (argv, err)
        json.loads(out)
    code, _, err = run(capsys, "report", vehicle, "--out", tmp_path / "report", "--workers", "1")
    assert code == 0, err
    assert any((tmp_path / "report").rglob("*.html"))
    autopilot = embedded_path("booster").read_text().split("[autopilot]", 1)[1]
    with_loop = folder / "rod_loop.toml"
    with_loop.write_text(vehicle.read_text() + "\n[autopilot]" + autopilot.split("\n[", 1)[0])
    code, out, err = run(capsys, "autopilot", with_loop, "--json", "--x-max", "2")
    assert code == 0, err
    assert json.loads(out)


def test_vehicle_file_nastran_errors_name_the_key(tmp_path):
    folder = tmp_path / "rod"
    shutil.copytree(DATA, folder)
    text = (folder / "rod_nastran.toml").read_text()
    cases = [
        (text.replace('units = "in-lbf-s"\n', ""), "units is missing"),
        (text.replace('grids = ["1:11"]', 'grids = ["1:11", 99]'), "grid 99"),
        (text.replace('plane = "xz"', 'plane = "xq"'), "plane 'xq'"),
        (text.replace("beam_modes_m1.op2", "missing.op2"), "missing.op2"),
        (text.replace("modes = [1, 3]", "modes = [1, 3, 3]"), "listed twice"),
        (text.replace('axis = "x"', 'axis = "x"\nwhatever = 1'), "whatever"),
    ]
    from flexdyn import InputError

    for k, (body, message) in enumerate(cases):
        p = folder / f"bad{k}.toml"
        p.write_text(body)
        with pytest.raises(InputError, match=message):
            load_vehicle(p)


def test_rigid_below_in_a_vehicle_file_is_a_frequency(tmp_path):
    folder = tmp_path / "rod"
    shutil.copytree(DATA, folder)
    text = (folder / "rod_nastran.toml").read_text()
    # 500 Hz puts the 457 Hz pair below the threshold: 3141.6 rad/s read as Hz would not
    p = folder / "high.toml"
    p.write_text(text.replace("modes = [1, 3]", 'modes = [3]\nrigid_below = "500 Hz"'))
    v = load_vehicle(p)
    assert [m.rigid for m in v.nastran.modes][:3] == [True, True, False]
    p.write_text(text.replace("modes = [1, 3]", 'modes = [3]\nrigid_below = "400 Hz"'))
    assert not load_vehicle(p).nastran.modes[0].rigid
