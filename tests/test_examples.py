"""Every script in examples/ runs (fast settings)."""

from __future__ import annotations

import runpy
import sys
from pathlib import Path

import pytest

EXAMPLES = sorted((Path(__file__).parents[1] / "examples").glob("*.py"))


@pytest.mark.parametrize("script", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_example_runs(script, tmp_path, monkeypatch, capsys):
    out = tmp_path / "figure.png"
    monkeypatch.setattr(sys, "argv", [script.name, "--out", str(out), "--fast"])
    runpy.run_path(str(script), run_name="__main__")
    assert out.exists() and out.stat().st_size > 1000
    assert capsys.readouterr().out
