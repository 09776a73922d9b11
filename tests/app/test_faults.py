"""Faults at the boundary (issue 17): nothing lost, nothing half-written, nothing outside --out.

Each test provokes the fault for real where it can (a killed process, an existing
file, a crash between two renames) and otherwise injects the operating system's
error (a full disk) at the call that would raise it.
"""

from __future__ import annotations

import errno
import json
import os
import signal
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import pytest

from flexdyn.app.cli import main
from flexdyn.app.study_file import load_study
from flexdyn.app.vehicle.load import embedded_path
from flexdyn.exceptions import InputError
from flexdyn.sweep.run import MANIFEST, load_results, run_sweep

DATA = Path(str(embedded_path("booster"))).parent


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def one_line_error(code: int, err: str) -> str:
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


# ---------------------------------------------------------------- sweeps
@pytest.fixture(scope="module")
def studies():
    study, _ = load_study()
    a = replace(study, n_samples=300, chunk_size=300)  # 3 gains x 300: 3 chunks
    b = replace(a, seed=a.seed + 1)  # another study (another seed)
    c = replace(a, chunk_size=150)  # the same draws, other chunks
    return a, b, c


def test_resume_of_another_study_is_refused(studies, tmp_path):
    """Resuming another study into a folder computed nothing and reported the old study's result;
    now the folder's manifest (hash of study and version) refuses it, whatever differs."""
    a, b, c = studies
    run_sweep(a, tmp_path / "r", stop_after=1)
    for other in (b, c):
        with pytest.raises(InputError, match="another study"):
            run_sweep(other, tmp_path / "r", resume=True)
    done = run_sweep(a, tmp_path / "r", resume=True)  # the same study resumes
    assert done.skipped == (0,) and done.computed == (1, 2)
    manifest = json.loads((tmp_path / "r" / MANIFEST).read_text())
    assert manifest["n_chunks"] == 3 and len(load_results(tmp_path / "r")["case"]) == 900


def test_chunks_without_manifest_are_refused(studies, tmp_path):
    a, _, _ = studies
    run_sweep(a, tmp_path / "r", stop_after=1)
    (tmp_path / "r" / MANIFEST).unlink()
    with pytest.raises(InputError, match="unknown study"):
        run_sweep(a, tmp_path / "r", resume=True)


def test_full_disk_leaves_no_partial_chunk(studies, tmp_path, monkeypatch):
    """ENOSPC while a chunk is written: one InputError, no .part file, earlier chunks intact."""
    import flexdyn.sweep.run as runmod

    a, _, _ = studies
    real = os.replace
    calls = {"n": 0}

    def replace_then_fail(src, dst):
        calls["n"] += 1
        if calls["n"] == 3:  # manifest, chunk 0, then chunk 1 fails
            raise OSError(errno.ENOSPC, "No space left on device")
        return real(src, dst)

    monkeypatch.setattr(runmod.os, "replace", replace_then_fail)
    with pytest.raises(InputError, match="No space left"):
        run_sweep(a, tmp_path / "r")
    names = sorted(p.name for p in (tmp_path / "r").iterdir())
    assert not [n for n in names if ".part" in n], names
    assert [n for n in names if n.startswith("chunk-")] == ["chunk-000000.parquet"]


def _children(pid: int) -> list[int]:
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            out.append(int(stat.parent.name))
    return out


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


@pytest.mark.skipif(not Path("/proc").is_dir(), reason="needs /proc to find the workers")
def test_killing_the_sweep_ends_its_workers(tmp_path):
    """SIGKILL to a 2-worker `flexdyn sweep`: its worker processes end within a few seconds."""
    study = tmp_path / "big.toml"
    text = (DATA / "booster_study.toml").read_text()
    study.write_text(
        text.replace("samples = 20000", "samples = 400000").replace(
            'vehicle = "booster"', f'vehicle = "{DATA / "booster.toml"}"'
        )
    )
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "flexdyn",
            "sweep",
            str(study),
            "--workers",
            "2",
            "--quiet",
            "--out",
            str(tmp_path / "out"),
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    workers: list[int] = []
    # wait for the pool to start: a deadline, not a count, since a loaded 2-core machine
    # can take tens of seconds to start three interpreters that import flexdyn
    deadline = time.monotonic() + 120.0
    while time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.1)
        workers = [c for c in _children(proc.pid) if _alive(c)]
        if len(workers) >= 2:
            break
    assert proc.poll() is None, f"the sweep ended (exit {proc.returncode}) before its pool"
    assert len(workers) >= 2, "the workers did not start"
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    deadline = time.monotonic() + 30.0
    while time.monotonic() < deadline and any(_alive(w) for w in workers):
        time.sleep(0.1)
    left = [w for w in workers if _alive(w)]
    for w in left:  # do not leave them running even if the test fails
        os.kill(w, signal.SIGKILL)
    assert not left


def test_unreachable_scheduler_is_one_line(capsys, tmp_path, monkeypatch):
    import flexdyn.sweep.run as runmod

    pytest.importorskip("dask.distributed")
    monkeypatch.setattr(runmod, "SCHEDULER_TIMEOUT_S", 1)
    t0 = time.perf_counter()
    code, _, err = run(
        capsys, "sweep", "--scheduler", "tcp://127.0.0.1:9", "--out", str(tmp_path / "o")
    )
    line = one_line_error(code, err)
    assert "cannot reach the Dask scheduler" in line and time.perf_counter() - t0 < 30


# ---------------------------------------------------------------- the report
def _vehicle(tmp_path: Path, name: str, file: str = "v.toml") -> Path:
    text = (
        (DATA / "saturn_class.toml")
        .read_text()
        .replace('name = "saturn_class"', f"name = {json.dumps(name)}")
    )
    text = text.replace(
        'analyses = ["beam_modes", "blending", "modal_errors"]', 'analyses = ["beam_modes"]'
    )
    path = tmp_path / file
    path.write_text(text)
    return path


@pytest.mark.parametrize("name", ["../pwned", "/tmp/pwned-abs", "sub/dir", "", ".hidden", "a" * 70])
def test_vehicle_names_cannot_escape_out(capsys, tmp_path, name):
    path = _vehicle(tmp_path, name)
    out = tmp_path / "rep"
    code, _, err = run(capsys, "report", str(path), "--out", str(out))
    line = one_line_error(code, err)
    assert "[vehicle] name" in line
    assert not out.exists() and not (tmp_path / "pwned").exists()
    assert not Path("/tmp/pwned-abs.html").exists()


def test_two_vehicles_with_one_name_keep_both_pages(capsys, tmp_path):
    a = _vehicle(tmp_path, "same", "a.toml")
    b = _vehicle(tmp_path, "same", "b.toml")
    # in this process (--workers 1): the pages' names, not the pool, are what is checked here
    argv = ["report", str(a), str(b), "--out", str(tmp_path / "rep"), "--json", "--workers", "1"]
    code, out, err = run(capsys, *argv)
    assert code == 0, err
    files = [p["file"] for p in json.loads(out)["pages"]]
    assert files == ["same.html", "same-2.html"]
    assert all((tmp_path / "rep" / f).is_file() for f in files)


def test_existing_file_as_out_is_untouched(capsys, tmp_path):
    target = tmp_path / "notes.txt"
    target.write_text("my notes")
    code, _, err = run(capsys, "report", str(_vehicle(tmp_path, "v")), "--out", str(target))
    assert "is a file" in one_line_error(code, err)
    assert target.read_text() == "my notes"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt", "v.toml"]


def test_foreign_folder_as_out_is_untouched(capsys, tmp_path):
    folder = tmp_path / "mine"
    folder.mkdir()
    (folder / "thesis.tex").write_text("x")
    code, _, err = run(capsys, "report", str(_vehicle(tmp_path, "v")), "--out", str(folder))
    assert "does not hold a flexdyn report" in one_line_error(code, err)
    assert (folder / "thesis.tex").read_text() == "x"


def test_killed_mid_write_keeps_the_old_report(capsys, tmp_path, monkeypatch):
    """An interrupt while the new pages are written: the old report stays, no temporaries."""
    import flexdyn.app.report.pages as rep

    path = _vehicle(tmp_path, "v")
    out = tmp_path / "rep"
    assert run(capsys, "report", str(path), "--out", str(out))[0] == 0
    before = (out / "v.html").read_text()

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(rep, "render_vehicles", interrupted)
    assert main(["report", str(path), "--out", str(out)]) == 130
    assert (out / "v.html").read_text() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep", "v.toml"]


def test_crash_between_the_renames_is_repaired(capsys, tmp_path):
    """The old report moved aside, the new one not yet in place: the next run puts the old one
    back before it starts, then replaces it; nothing is left over."""
    path = _vehicle(tmp_path, "v")
    out = tmp_path / "rep"
    assert run(capsys, "report", str(path), "--out", str(out))[0] == 0
    out.rename(tmp_path / ".rep.old")  # the state a crash between the renames leaves
    assert run(capsys, "report", str(path), "--out", str(out))[0] == 0
    assert (out / "index.html").is_file()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep", "v.toml"]


def test_full_disk_while_writing_the_report(capsys, tmp_path, monkeypatch):
    import flexdyn.app.report.pages as rep

    path = _vehicle(tmp_path, "v")
    real = Path.write_text

    def full(self, *args, **kwargs):
        if self.name.endswith(".html"):
            raise OSError(errno.ENOSPC, "No space left on device")
        return real(self, *args, **kwargs)

    monkeypatch.setattr(rep.Path, "write_text", full)
    code, _, err = run(capsys, "report", str(path), "--out", str(tmp_path / "rep"))
    assert "No space left" in one_line_error(code, err)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["v.toml"]


# ---------------------------------------------------------------- other outputs
@pytest.mark.parametrize(
    "argv",
    [
        ["errors", "--samples", "100", "--csv", "{dir}"],
        ["simulate", "--duration", "35", "--modes", "1", "--out", "{dir}"],
        ["blend", "--plot", "{dir}"],
        ["sweep", "--out", "{file}"],
        ["errors", "--samples", "100", "--csv", "/proc/flexdyn-no/table.csv"],
    ],
)
def test_outputs_into_folders_files_and_read_only_places(capsys, tmp_path, argv):
    folder = tmp_path / "a-folder"
    folder.mkdir()
    file = tmp_path / "a-file"
    file.write_text("keep")
    argv = [a.format(dir=folder, file=file) for a in argv]
    code, _, err = run(capsys, *argv)
    one_line_error(code, err)
    assert file.read_text() == "keep" and list(folder.iterdir()) == []
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a-file", "a-folder"]


def test_full_disk_on_a_csv_output(capsys, tmp_path, monkeypatch):
    import flexdyn.app.files as files

    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(files.os, "replace", full)
    code, _, err = run(capsys, "errors", "--samples", "100", "--csv", str(tmp_path / "t.csv"))
    assert "No space left" in one_line_error(code, err)
    assert list(tmp_path.iterdir()) == []


def test_broken_pipe_is_quiet():
    """`flexdyn blend | head -1` ends quietly (exit 0, nothing on stderr)."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "flexdyn", "blend", "--json"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    assert proc.stdout is not None and proc.stderr is not None
    proc.stdout.readline()
    proc.stdout.close()  # the reader leaves after one line
    err = proc.stderr.read().decode()
    proc.stderr.close()
    assert proc.wait() == 0 and "Error" not in err, err
