"""Packaging as users get it (issue 15, item 6): the built wheel works without the repository.

The wheel is built from this tree, installed with no dependencies into a fresh virtual
environment that sees the test environment's numpy, SciPy, python-control, ... (through
a path file, so no download is needed) but not this repository, and run from a folder
outside it: ``flexdyn report`` on the embedded vehicles, ``python -m flexdyn``, and the
package's data files read from the installed copy.
"""

from __future__ import annotations

import os
import subprocess
import sys
import sysconfig
import venv
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[1]


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("wheel")
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--quiet",
            "--no-deps",
            "--no-build-isolation",
            "--wheel-dir",
            str(out),
            str(ROOT),
        ],
        check=True,
        capture_output=True,
    )
    (found,) = out.glob("flexdyn-*.whl")
    return found


def test_wheel_holds_the_data_and_the_metadata(wheel):
    names = zipfile.ZipFile(wheel).namelist()
    for data in (
        "booster.toml",
        "hermes.toml",
        "saturn_class.toml",
        "booster_study.toml",
        "booster_t80_modes.csv",
    ):
        assert f"flexdyn/data/{data}" in names, data
    assert "flexdyn/py.typed" in names
    assert not any(n.startswith(("tests/", "docs/", "benchmarks/")) for n in names)
    meta = next(n for n in names if n.endswith(".dist-info/METADATA"))
    text = zipfile.ZipFile(wheel).read(meta).decode()
    for dep in ("numpy", "scipy", "control", "matplotlib", "pint"):
        assert f"Requires-Dist: {dep}" in text, dep
    entry = next(n for n in names if n.endswith(".dist-info/entry_points.txt"))
    assert "flexdyn = flexdyn.app.cli:main" in zipfile.ZipFile(wheel).read(entry).decode()


@pytest.mark.slow
def test_installed_wheel_runs_the_report_outside_the_repository(wheel, tmp_path):
    env_dir = tmp_path / "venv"
    venv.create(env_dir, with_pip=False)
    py = env_dir / "bin" / "python"
    site = Path(
        subprocess.run(
            [str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
    )
    # the dependencies, not flexdyn: this environment's site-packages as a plain path
    # (its editable-install hook is a .pth inside it, which a path entry does not run)
    (site / "deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "--python",
            str(py),
            "install",
            "--quiet",
            "--no-deps",
            str(wheel),
        ],
        check=True,
        capture_output=True,
    )
    work = tmp_path / "elsewhere"
    work.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env["MPLBACKEND"] = "Agg"

    def run(*argv: str) -> str:
        done = subprocess.run(argv, cwd=work, env=env, capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        return done.stdout

    where = run(str(py), "-c", "import flexdyn; print(flexdyn.__file__)")
    assert Path(where.strip()).is_relative_to(env_dir), where
    assert run(str(py), "-m", "flexdyn", "--version").startswith("flexdyn ")
    out = run(str(env_dir / "bin" / "flexdyn"), "report", "--out", "report", "--quiet")
    assert out == ""
    pages = sorted(p.name for p in (work / "report").glob("*.html"))
    assert pages == [
        "booster.html",
        "booster_flight.html",
        "hermes.html",
        "hermes_3axis.html",
        "index.html",
        "saturn_class.html",
    ]
    page = (work / "report" / "hermes.html").read_text()
    assert "Vehicle file: <code>embedded</code>" in page and "This analysis failed" not in page
