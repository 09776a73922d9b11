"""Sweeps: determinism across executors, resume, error isolation, summaries."""

from __future__ import annotations

import builtins
from dataclasses import replace

import numpy as np
import pytest

from flexdyn import InputError
from flexdyn.app.study_file import load_study
from flexdyn.sweep.run import load_results, run_sweep
from flexdyn.sweep.study import CorrelatedGroup, Parameter, Study
from flexdyn.sweep.summary import clopper_pearson, summarize


@pytest.fixture(scope="module")
def small():
    study, _ = load_study()
    return replace(study, n_samples=400, chunk_size=300)  # 3 gains x 400 = 1200 cases, 4 chunks


def _same(a, b) -> bool:
    """Bit-for-bit equal tables."""
    return a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)


def test_local_processes_identical(small, tmp_path):
    run_sweep(small, tmp_path / "one")
    run_sweep(small, tmp_path / "two", workers=2)
    assert _same(load_results(tmp_path / "one"), load_results(tmp_path / "two"))


@pytest.mark.slow
def test_dask_local_cluster_identical(small, tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    run_sweep(small, tmp_path / "local")
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        run_sweep(small, tmp_path / "dask", scheduler=client)
    assert _same(load_results(tmp_path / "local"), load_results(tmp_path / "dask"))


def test_killed_and_resumed_equals_uninterrupted(small, tmp_path):
    run_sweep(small, tmp_path / "full")
    part = run_sweep(small, tmp_path / "cut", stop_after=2)  # the 'kill'
    assert len(part.computed) == 2
    (tmp_path / "cut" / ".chunk-000003.parquet.part").write_bytes(b"half-written")  # a torn write
    with pytest.raises(InputError, match="--resume"):
        run_sweep(small, tmp_path / "cut")
    again = run_sweep(small, tmp_path / "cut", resume=True)
    assert len(again.skipped) == 2 and len(again.computed) == small.n_chunks - 2
    assert _same(load_results(tmp_path / "full"), load_results(tmp_path / "cut"))


class _RaisesOnCase:
    """An evaluator that fails on one case (a worker raising) and works on the rest."""

    def __init__(self, inner, bad):
        self.inner, self.bad = inner, bad

    def __call__(self, cols):
        if np.any(cols["case"] == self.bad):
            raise RuntimeError(f"case {self.bad} is broken")
        return self.inner(cols)


def test_a_failing_case_is_recorded_and_nothing_else_lost(small, tmp_path):
    bad = replace(small, evaluator=_RaisesOnCase(small.evaluator, 301))
    run_sweep(bad, tmp_path / "bad", workers=2)
    run_sweep(small, tmp_path / "good")
    t, ref = load_results(tmp_path / "bad"), load_results(tmp_path / "good")
    err = t["error"].astype(str)
    assert (err != "").sum() == 1 and "case 301 is broken" in err[301]
    ok = err == ""
    for k in ref:  # the broken case's chunk-mates are re-run one at a time: equal to rounding
        if k.startswith("m_"):
            np.testing.assert_allclose(t[k][ok], ref[k][ok], rtol=1e-12, atol=1e-14)
    assert summarize(t, small.names()).failed_cases == 1


def test_without_pyarrow_results_are_npz(small, tmp_path, monkeypatch):
    real_import = builtins.__import__

    def no_pyarrow(name, *args, **kwargs):
        if name.startswith("pyarrow"):
            raise ImportError("pyarrow hidden for this test")
        return real_import(name, *args, **kwargs)

    run_sweep(small, tmp_path / "pq")
    monkeypatch.setattr(builtins, "__import__", no_pyarrow)
    run_sweep(small, tmp_path / "np")
    assert list((tmp_path / "np").glob("chunk-*.npz")) and not list(
        (tmp_path / "np").glob("*.parquet")
    )
    t_np = load_results(tmp_path / "np")
    monkeypatch.setattr(builtins, "__import__", real_import)
    t_pq = load_results(tmp_path / "pq")
    for k in t_pq:
        if k != "error":
            np.testing.assert_array_equal(t_np[k], t_pq[k])


def test_summary_against_direct_computation(small, tmp_path):
    run_sweep(small, tmp_path / "s")
    t = load_results(tmp_path / "s")
    s = summarize(t, small.names(), worst_by=["display_bound"])
    unstable = np.sum(t["m_stable"] < 0.5)
    assert s.probability_unstable == pytest.approx(unstable / t["case"].size)
    lo, hi = s.probability_unstable_ci
    assert lo < s.probability_unstable < hi
    assert s.worst["display_bound"][0]["display_bound"] == pytest.approx(
        np.max(t["m_display_bound"])
    )
    assert set(np.unique(t["gain"])) == {0.8, 1.0, 1.25}


def test_clopper_pearson_reference_values():
    """Clopper & Pearson (1934); e.g. 0 of 10: [0, 0.3085], 5 of 10: [0.1871, 0.8129]."""
    assert clopper_pearson(0, 10) == pytest.approx((0.0, 0.30850), abs=1e-5)
    assert clopper_pearson(5, 10) == pytest.approx((0.18709, 0.81291), abs=1e-5)
    assert clopper_pearson(10, 10)[1] == 1.0


def test_correlated_groups_and_grids():
    def ev(cols):
        return {"sum": cols["x"] + cols["y"]}

    st = Study(
        "t",
        (
            Parameter("x", "normal", mean=1.0, std=2.0),
            Parameter("y", "normal", std=1.0),
            Parameter("g", "grid", values=(1.0, 2.0)),
        ),
        n_samples=20_000,
        seed=1,
        chunk_size=50_000,
        evaluator=ev,
        groups=(CorrelatedGroup(("x", "y"), ((1.0, 0.8), (0.8, 1.0))),),
    )
    cols = st.draw(0)
    assert st.n_cases == 40_000 and np.unique(cols["g"]).tolist() == [1.0, 2.0]
    r = np.corrcoef(cols["x"], cols["y"])[0, 1]
    assert r == pytest.approx(0.8, abs=0.01) and np.std(cols["x"]) == pytest.approx(2.0, rel=0.02)
    with pytest.raises(InputError, match="positive definite"):
        Study(
            "t",
            (Parameter("x", "normal", std=1.0), Parameter("y", "normal", std=1.0)),
            10,
            0,
            10,
            ev,
            groups=(CorrelatedGroup(("x", "y"), ((1.0, 1.5), (1.5, 1.0))),),
        )
    np.testing.assert_array_equal(st.draw(0)["x"], cols["x"])  # deterministic


def test_study_file_errors(tmp_path):
    bad = tmp_path / "s.toml"
    bad.write_text(
        '[study]\nvehicle = "booster"\nsamples = 10\n[parameters]\npsi99 = { distribution = "uniform", low = 0, high = 1 }\n'
    )
    with pytest.raises(InputError, match="psi99"):
        load_study(bad)
    bad.write_text(
        '[study]\nvehicle = "booster"\nsamples = 10\n[parameters]\npsi11 = { distribution = "cauchy" }\n'
    )
    with pytest.raises(InputError, match="distribution 'cauchy'"):
        load_study(bad)
