"""The HTML report: complete pages, inline figures, a failing analysis kept in its section."""

from __future__ import annotations

import json
import re

import pytest

from flexdyn.app import sections
from flexdyn.app.cli import main
from flexdyn.app.report import write_report


def test_report_writes_index_and_pages(tmp_path):
    out = tmp_path / "rep"
    summary = write_report(None, out)
    index = (out / "index.html").read_text()
    page = (out / "booster.html").read_text()
    assert "booster.html" in index
    assert page.count("<svg") >= 1
    assert not re.search(r"""(src|href)=["']https?:""", page)  # nothing loaded from outside
    assert "0.416401" in page  # the weights table
    assert all(s["ok"] for p in summary["pages"] for s in p["sections"])
    # rewriting replaces the folder whole, leaving no temporary folders behind
    write_report(None, out)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]


def test_failing_analysis_is_shown_and_others_kept(tmp_path, monkeypatch):
    def broken(v):
        raise RuntimeError("deliberate failure")

    monkeypatch.setitem(sections.SECTIONS, "blending", ("Blending", broken))
    summary = write_report(None, tmp_path / "rep")
    page = (tmp_path / "rep" / "booster.html").read_text()
    assert "deliberate failure" in page and "Parameters" in page
    status = {s["analysis"]: s for s in summary["pages"][0]["sections"]}
    assert status["blending"]["ok"] is False


def test_report_cli_json(tmp_path, capsys):
    code = main(["report", "--out", str(tmp_path / "r"), "--json"])
    assert code == 0
    d = json.loads(capsys.readouterr().out)
    assert d["index"].endswith("index.html")


def test_report_bad_vehicle(tmp_path, capsys):
    code = main(["report", str(tmp_path / "missing.toml"), "--out", str(tmp_path / "r")])
    assert code == 2
    assert not (tmp_path / "r").exists()
    assert "cannot read" in capsys.readouterr().err


@pytest.mark.parametrize("name", ["index.html", "booster.html"])
def test_pages_are_complete_html(tmp_path, name):
    write_report(None, tmp_path / "r")
    text = (tmp_path / "r" / name).read_text()
    assert text.startswith("<!DOCTYPE html>") and text.rstrip().endswith("</html>")
    assert "flexdyn 0." in text and "generated" in text
