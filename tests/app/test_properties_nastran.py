"""Any Nastran file, any option of ``flexdyn import-modes``: a result or exit 2 with one line.

The inputs are the real runs of ``tests/data/nastran`` damaged in the ways
files get damaged (bytes overwritten inside records, so that the framing
survives and the decoders see garbage; truncation; insertion; text lines
replaced), and every option given any value. The contract is the one of
``test_properties.py``.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st
from test_properties import FAST, NUMBERS, _mutations, assert_contract, run_longer

from flexdyn import InputError, import_nastran, read_nastran

DATA = Path(__file__).resolve().parents[1] / "data" / "nastran"
OP2_BYTES = {
    name: (DATA / name).read_bytes() for name in ("beam_modes_m1.op2", "mode_solid_shell_bar.op2")
}
F06_TEXT = (DATA / "beam_modes.f06").read_text(encoding="latin-1")
BDF_TEXT = (DATA / "mode_solid_shell_bar.bdf").read_text()
ROD = ["--grids", "1:11", "--units", "in-lbf-s"]
WORDS = st.one_of(
    st.binary(min_size=4, max_size=4),
    st.sampled_from(
        [
            b"\x00\x00\xc0\x7f",
            b"\x00\x00\x80\x7f",
            b"\xff\xff\xff\x7f",
            b"\x00\x00\x00\x80",
            b"\x00\x00\x00\x00",
            b"\x01\x00\x00\x00",
            b"\xff\xff\xff\xff",
        ]
    ),
)


@st.composite
def op2_damage(draw: st.DrawFn) -> tuple[str, str, list[tuple[int, bytes]]]:
    """A recipe (file, kind, edits), small to print; :func:`apply_damage` makes the bytes."""
    name = draw(st.sampled_from(sorted(OP2_BYTES)))
    n = len(OP2_BYTES[name])
    how = draw(st.sampled_from(["words", "bytes", "cut", "insert"]))
    if how == "words":  # garbage inside records: the framing is intact
        edits = [
            (draw(st.integers(0, n // 4 - 1)) * 4, draw(WORDS))
            for _ in range(draw(st.integers(1, 8)))
        ]
    elif how == "bytes":
        edits = [(draw(st.integers(0, n - 1)), draw(st.binary(min_size=1, max_size=1)))]
    elif how == "cut":
        edits = [(draw(st.integers(0, n)), b"")]
    else:
        edits = [(draw(st.integers(0, n)), draw(st.binary(min_size=1, max_size=16)))]
    return name, how, edits


def apply_damage(recipe: tuple[str, str, list[tuple[int, bytes]]]) -> bytes:
    name, how, edits = recipe
    data = bytearray(OP2_BYTES[name])
    for at, chunk in edits:
        if how == "cut":
            data = data[:at]
        elif how == "insert":
            data[at:at] = chunk
        else:
            data[at : at + len(chunk)] = chunk
    return bytes(data)


@FAST
@given(recipe=op2_damage(), grids=st.booleans())
def test_damaged_op2_files(recipe, grids, tmp_path):
    path = tmp_path / "run.op2"
    path.write_bytes(apply_damage(recipe))
    try:
        read_nastran(path)
    except InputError as exc:
        assert str(path) in str(exc)
    assert_contract(["import-modes", str(path), "--json", *(ROD if grids else [])], str(path))


@FAST
@given(text=_mutations(F06_TEXT), grids=st.booleans())
def test_damaged_f06_files(text, grids, tmp_path):
    path = tmp_path / "run.f06"
    path.write_text(text, encoding="latin-1", errors="replace")
    assert_contract(["import-modes", str(path), "--json", *(ROD if grids else [])], str(path))


@FAST
@given(
    data=st.data(),
    junk=st.sampled_from(["nan", "1E999", "-0.0", "abc", "", "1.0E", "9" * 40, "-1.0E+00"]),
)
def test_f06_numbers_replaced(data, junk, tmp_path):
    """One number of the eigenvalue table or of an eigenvector replaced by junk."""
    lines = F06_TEXT.splitlines()
    numbered = [i for i, ln in enumerate(lines) if "E+0" in ln or "E-0" in ln]
    i = data.draw(st.sampled_from(numbered))
    parts = lines[i].split()
    k = data.draw(st.integers(0, len(parts) - 1))
    parts[k] = junk
    lines[i] = "   " + "   ".join(parts)
    path = tmp_path / "run.f06"
    path.write_text("\n".join(lines), encoding="latin-1")
    assert_contract(["import-modes", str(path), "--json", *ROD], str(path))


@FAST
@given(text=_mutations(BDF_TEXT))
def test_damaged_bulk_data(text, tmp_path):
    path = tmp_path / "model.bdf"
    path.write_text(text, encoding="utf-8")
    argv = [
        "import-modes",
        str(DATA / "mode_solid_shell_bar.f06"),
        "--grids",
        "25",
        "21",
        "17",
        "2",
        "8",
        "11",
        "--axis",
        "z",
        "--plane",
        "zy",
        "--units",
        "si",
        "--normalization",
        "max",
        "--bdf",
        str(path),
        "--json",
    ]
    assert_contract(argv, str(path))


#: (option, fixed arguments, what the error must name): every value is fuzzed.
OPTIONS = [
    ("--grids", ["--units", "in-lbf-s"], "grid"),
    ("--axis", ROD, "axis"),
    ("--plane", ROD, "plane"),
    ("--units", ["--grids", "1:11"], "units"),
    ("--modes", ROD, "mode"),
    ("--normalization", ROD, "normalization"),
    ("--reference-station", [*ROD, "--normalization", "station"], "station"),
    ("--slopes", ROD, "slopes"),
    ("--rigid-below", ROD, "rigid-below"),
    ("--bdf", ROD, "bdf"),
    ("--mass-matrix", ROD, "mass"),
]


@pytest.mark.parametrize(("option", "fixed", "names"), OPTIONS, ids=[o[0] for o in OPTIONS])
@FAST
@given(
    value=st.one_of(
        NUMBERS,
        st.sampled_from(
            [
                "1:11",
                "11:1",
                "0",
                "x",
                "xy",
                "zx",
                "-x",
                "in-lbm-s",
                "1:1000000000",
                "3 in",
                "30 ft",
            ]
        ),
    )
)
def test_every_import_modes_option(option, fixed, names, value, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # a path-like value never lands in the repository
    assert_contract(
        ["import-modes", str(DATA / "beam_modes.f06"), "--json", *fixed, f"{option}={value}"],
        names,
        value,
    )


@pytest.mark.parametrize("kind", ["file", "folder", "missing-folder", "empty"])
def test_import_modes_out(kind, tmp_path, capsys):
    out = {
        "file": tmp_path / "modes.csv",
        "folder": tmp_path,
        "missing-folder": tmp_path / "no" / "modes.csv",
        "empty": "",
    }[kind]
    assert_contract(
        ["import-modes", str(DATA / "beam_modes.f06"), *ROD, "--out", str(out)], str(out) or "out"
    )


@FAST
@given(text=_mutations((DATA / "rod_nastran.toml").read_text()))
def test_mutated_nastran_vehicle_files(text, tmp_path):
    folder = tmp_path / "rod"
    if not folder.exists():
        shutil.copytree(DATA, folder)
    path = folder / "mutated.toml"
    path.write_text(text, encoding="utf-8")
    try:
        from flexdyn import load_vehicle

        load_vehicle(path)
    except InputError as exc:
        assert str(path) in str(exc)
    assert_contract(["check", str(path), "--json"], str(path))


def test_a_damaged_file_through_the_library_is_an_input_error(tmp_path):
    path = tmp_path / "run.op2"
    path.write_bytes(OP2_BYTES["beam_modes_m1.op2"][:5000])
    with pytest.raises(InputError, match="run.op2"):
        import_nastran(path, grids=[1, 2], units="si")


@pytest.mark.fuzz
def test_fuzz_nastran_longer():
    """`make fuzz`: every property above with many more examples."""
    assert run_longer(__file__) == 0
