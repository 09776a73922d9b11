"""The HTML report: complete pages, inline figures, a failing analysis kept in its section."""

from __future__ import annotations

import json
import re

import pytest

from flexdyn.app.cli import main
from flexdyn.app.report import sections
from flexdyn.app.report.pages import write_report
from flexdyn.app.vehicle.load import embedded_path, load_vehicle
from flexdyn.exceptions import InputError


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """One report of the embedded vehicles, shared by the read-only tests."""
    out = tmp_path_factory.mktemp("report") / "rep"
    return out, write_report(None, out, workers=1)  # the pool is tested apart (workers 1 vs 2)


def test_report_writes_index_and_pages(built):
    out, summary = built
    index = (out / "index.html").read_text()
    page = (out / "booster.html").read_text()
    assert "booster.html" in index
    assert page.count("<svg") >= 1
    assert not re.search(r"""(src|href)=["']https?:""", page)  # nothing loaded from outside
    assert "0.416401" in page  # the weights table
    assert all(s["ok"] for p in summary["pages"] for s in p["sections"])
    assert {s["analysis"] for s in summary["pages"][0]["sections"]} == {
        "blending",
        "modal_errors",
        "autopilot",
        "sweeps",
    }
    assert {p["name"] for p in summary["pages"]} == {
        "booster",
        "saturn_class",
        "hermes",
        "booster_flight",
        "hermes_3axis",
    }
    flight = (out / "booster_flight.html").read_text()
    assert "Flight control across the flight" in flight and "exclusion zone" in flight
    assert "Blending against filtering" in flight and flight.count("<svg") >= 4
    assert "Flown through the design wind" in flight and "load-relief" in flight
    six = (out / "hermes_3axis.html").read_text()
    assert "The spacecraft in six degrees of freedom" in six and "effective masses" in six
    assert "Three-axis attitude loop" in six and "(certified;" in six and six.count("<svg") >= 1


def test_report_polish(built):
    """Issue 15 (report polish, part): no absolute paths, saturation apart from the modes table,
    each identified mode with its regime."""
    out, _ = built
    for name in ("booster", "hermes", "saturn_class"):
        page = (out / f"{name}.html").read_text()
        assert "Vehicle file: <code>embedded</code>" in page
        assert "/src/flexdyn/data" not in page
    hermes = (out / "hermes.html").read_text()
    assert "<th>regime</th>" in hermes and "time in saturation (s)" in hermes
    assert "<td>saturation (s)</td>" not in hermes


def test_embedded_vehicle_by_name():
    from flexdyn.app.vehicle.load import load_vehicle

    v = load_vehicle("hermes")
    assert v.name == "hermes" and v.path == "<embedded:hermes>" and v.arrays is not None


def test_rewrite_replaces_whole_folder(tmp_path, monkeypatch):
    """Rewriting replaces the folder whole and leaves no temporary folders behind."""
    for name in list(sections.SECTIONS):
        monkeypatch.setitem(sections.SECTIONS, name, (name, lambda v: "<p>x</p>"))
    out = tmp_path / "rep"
    write_report(None, out, workers=1)  # monkeypatched sections live in this process only
    (out / "stale.txt").write_text("old")
    write_report(None, out, workers=1)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]
    assert not (out / "stale.txt").exists()


def test_failing_analysis_is_shown_and_others_kept(tmp_path, monkeypatch):
    def broken(v):
        raise RuntimeError("deliberate failure")

    for name in list(sections.SECTIONS):
        monkeypatch.setitem(sections.SECTIONS, name, (name, lambda v: "<p>kept</p>"))
    monkeypatch.setitem(sections.SECTIONS, "blending", ("Blending", broken))
    summary = write_report(None, tmp_path / "rep", workers=1)
    page = (tmp_path / "rep" / "booster.html").read_text()
    assert "deliberate failure" in page and "Parameters" in page and "kept" in page
    status = {s["analysis"]: s for s in summary["pages"][0]["sections"]}
    assert status["blending"]["ok"] is False


def test_report_cli_json(tmp_path, capsys, monkeypatch):
    for name in list(sections.SECTIONS):
        monkeypatch.setitem(sections.SECTIONS, name, (name, lambda v: "<p>z</p>"))
    code = main(["report", "--out", str(tmp_path / "r"), "--json", "--workers", "1"])
    assert code == 0
    d = json.loads(capsys.readouterr().out)
    assert d["index"].endswith("index.html")


def test_report_bad_vehicle(tmp_path, capsys):
    code = main(["report", str(tmp_path / "missing.toml"), "--out", str(tmp_path / "r")])
    assert code == 2
    assert not (tmp_path / "r").exists()
    assert "cannot read" in capsys.readouterr().err


@pytest.mark.parametrize("name", ["index.html", "booster.html"])
def test_pages_are_complete_html(built, name):
    text = (built[0] / name).read_text()
    assert text.startswith("<!DOCTYPE html>") and text.rstrip().endswith("</html>")
    assert "flexdyn 0." in text and "generated" in text


def test_root_locus_window_follows_the_modes(booster):
    """Issue 15: a 25 rad/s bending mode fell off the fixed 14 rad/s window."""
    import matplotlib

    matplotlib.use("Agg")
    from dataclasses import replace

    import matplotlib.pyplot as plt

    from flexdyn.app.plots.figures import plot_root_locus
    from flexdyn.control.autopilot import PitchLoop

    params = replace(booster.autopilot, omega_rad_s=(5.039, 25.0))
    fig = plot_root_locus(PitchLoop(params, (0.0, 0.0)).root_locus(x_max=5.0))
    assert fig.axes[0].get_ylim()[1] >= 25.0
    plt.close(fig)


def test_sweep_histograms_and_heat_map_are_labelled(booster, tmp_path):
    """Issue 15 (report polish): the sweep histograms had no axis labels or units; the heat map's
    row labels were about 5 px."""
    import matplotlib

    matplotlib.use("Agg")
    from dataclasses import replace

    import matplotlib.pyplot as plt

    from flexdyn.app.plots.figures import plot_error_table, plot_sweep
    from flexdyn.app.study_file import load_study
    from flexdyn.sensing.modal_errors import grouped_table
    from flexdyn.sweep.run import load_results, run_sweep
    from flexdyn.sweep.summary import summarize

    study, opts = load_study()
    study = replace(study, n_samples=200, chunk_size=600)
    run_sweep(study, tmp_path / "s")
    table = load_results(tmp_path / "s")
    fig = plot_sweep(table, summarize(table, study.names(), worst_by=opts["worst_by"]))
    for ax in fig.axes:
        assert ax.get_ylabel() == "cases" and "(" in ax.get_xlabel()
    plt.close(fig)
    m = booster.require_modes()
    gt = grouped_table(m.slopes_at(booster.stations_m), m.slopes_at(booster.nose_station_m))
    fig = plot_error_table(gt)
    labels = fig.axes[0].get_yticklabels()
    assert len(labels) == len(gt.groups) and min(t.get_fontsize() for t in labels) >= 8
    plt.close(fig)


def test_no_negative_zero_in_the_report(built):
    """Issue 15 (report polish): damping values printed as "-0.0000" (a marginal -4e-6)."""
    out, _ = built
    for page in out.glob("*.html"):
        assert "-0.0000" not in page.read_text(), page.name


def _text(page: str) -> str:
    """A page without what differs between runs: the time stamp and the SVG ids."""
    page = re.sub(r"generated [0-9-]+ [0-9:]+ UTC", "", page)
    return re.sub(r"<svg.*?</svg>", "<svg/>", page, flags=re.S)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["booster", "hermes"])  # hermes: its attitude section in parts
def test_parallel_report_equals_the_sequential_one(tmp_path, name):
    """The analyses in two processes give the same pages as in this one, in the same order."""
    booster = str(embedded_path(name))
    one = write_report([booster], tmp_path / "one", workers=1)
    two = write_report([booster], tmp_path / "two", workers=2)
    a = (tmp_path / "one" / f"{name}.html").read_text()
    b = (tmp_path / "two" / f"{name}.html").read_text()
    assert _text(a) == _text(b)
    assert a.count("<svg") == b.count("<svg") > 0
    names = [[s["analysis"] for s in p["sections"]] for p in (one["pages"][0], two["pages"][0])]
    assert names[0] == names[1] == list(load_vehicle(booster).analyses)


def test_report_workers_must_be_positive(tmp_path):
    with pytest.raises(InputError, match="workers"):
        write_report(None, tmp_path / "r", workers=0)


# ---------------------------------------------------------------- issue 24, item 4: the report speaks up
def _visible(page: str) -> str:
    """The page without its figures (their text is drawn as paths) and its style sheet."""
    page = re.sub(r"<svg.*?</svg>", "", page, flags=re.S)
    return re.sub(r"<style>.*?</style>", "", page, flags=re.S)


def test_unstable_results_are_announced_at_the_top(built):
    """hermes.html said "stable NO" in a table row, hermes_3axis.html "unstable" in a caption."""
    out, _ = built
    for name, section in (("hermes", "attitude"), ("hermes_3axis", "spacecraft")):
        page = _visible((out / f"{name}.html").read_text())
        after_title = page.split("</h1>", 1)[1]
        assert after_title.lstrip().startswith('<div class="alert" role="alert">'), name
        box = after_title.split("</div>", 1)[0]
        assert "UNSTABLE" in box and f'href="#{section}"' in box, box
        assert f"id='{section}'" in page
    booster = _visible((out / "booster.html").read_text())  # stable nominal and at +-10 %
    assert 'role="alert"' not in booster


def test_values_at_round_off_print_as_zero(built):
    """-1.77636e-15 (a row sum of 1), 1.47e-16 and negative effective masses (kg) were printed."""
    out, _ = built
    for page in out.glob("*.html"):
        text = _visible(page.read_text())
        assert "-1.77636e-15" not in text and "1.47444e-16" not in text, page.name
        for cell in re.findall(r"<td>([-+]?[0-9][-+0-9.e]*)</td>", text):
            x = float(cell)
            assert x == 0 or abs(x) > 1e-14, (page.name, cell)
    six = _visible((out / "hermes_3axis.html").read_text())
    held = six.split("Hub held", 1)[1].split("</table>", 1)[0]
    masses = [float(c) for c in re.findall(r"<td>([-+]?[0-9][-+0-9.e]*)</td>", held)]
    assert masses and min(masses) >= 0  # an effective mass is never negative


def test_the_table_formats_relative_to_its_column():
    from flexdyn.app.html import fmt, table

    html = table(["a", "b"], [[1.0, 3e-17], [-1.7763568394002505e-15, 2e-17], [0.5, -1e-18]])
    cells = re.findall(r"<td>([^<]*)</td>", html)
    assert cells == ["1", "3e-17", "0", "2e-17", "0.5", "-1e-18"]  # column b's scale is 3e-17
    assert fmt(1e-11, 1.0) == "1e-11" and fmt(1e-11, 1e3) == "0" and fmt(float("nan")) == "nan"


def test_no_entity_is_escaped_twice(built):
    """The booster Bode caption showed a literal L(j&omega;)."""
    out, _ = built
    for page in out.glob("*.html"):
        text = _visible(page.read_text())
        assert not re.search(r"&amp;[a-zA-Z]+;", text), page.name
    assert "L(jω)" in (out / "booster.html").read_text()


def test_a_link_bar_between_the_pages(built):
    out, summary = built
    files = ["index.html", *(p["file"] for p in summary["pages"])]
    for name in files:
        page = (out / name).read_text()
        nav = re.search(r"<nav class='pages'[^>]*>(.*?)</nav>", page, flags=re.S)
        assert nav, name
        assert re.findall(r"href='([^']+)'", nav.group(1)) == files
        assert 'aria-current="page"' in nav.group(1) and "<!--flexdyn-nav-->" not in page


def test_no_dangling_reference(built):
    """booster_flight.html pointed to a modal-error section it does not have."""
    out, _ = built
    for page in out.glob("*.html"):
        text = page.read_text()
        ids = set(re.findall(r"id=['\"]([^'\"]+)['\"]", text))
        for target in re.findall(r"href=['\"]#([^'\"]+)['\"]", text):
            assert target in ids, (page.name, target)
        for section in re.findall(r"see the ([\w-]+) section", _visible(text)):
            pytest.fail(f"{page.name}: unlinked reference to the {section} section")
    assert "modal-error section" not in (out / "booster_flight.html").read_text()
    assert "href='#modal_errors'" in (out / "booster.html").read_text()


def test_symbols_are_defined_with_units(built):
    page = _visible((built[0] / "hermes.html").read_text())
    assert "w* = a l &omega; (dimensionless)" in page and "wave transit time a l (in s)" in page
    assert "K<sub>n</sub> (dimensionless)" in page and "k<sub>n</sub> (dimensionless)" in page


def test_one_frequency_and_one_angle_unit_per_page(built):
    """Default rad/s and deg: no Hz, no rad alone in any page's tables and text."""
    out, _ = built
    for page in out.glob("*.html"):
        text = _visible(page.read_text())
        assert not re.search(r"\bHz\b", text), page.name
        assert not re.search(r"\(rad\)|(?<!/)\brad\b(?!/)", text), page.name


def test_the_report_in_hz_and_rad(tmp_path):
    """--frequency-unit hz --angle-unit rad: every frequency in Hz, every angle in rad, the
    values converted (the booster's rigid-body mode, 0.985 rad/s in the default report)."""
    out = tmp_path / "r"
    argv = ["report", str(embedded_path("booster")), "--out", str(out), "--quiet"]
    code = main([*argv, "--workers", "1", "--frequency-unit", "hz", "--angle-unit", "rad"])
    assert code == 0
    text = _visible((out / "booster.html").read_text())
    assert "rad/s" not in text and not re.search(r"\bdeg\b|&deg;|°", text)
    assert "frequency (Hz)" in text and "RMS attitude error (rad)" in text
    wn = float(re.search(r"Rigid-body mode: ([0-9.]+) Hz", text).group(1))
    from flexdyn.control.autopilot import PitchLoop

    w_rad_s, _ = PitchLoop(load_vehicle("booster").autopilot).rigid_body_mode()
    assert wn == pytest.approx(w_rad_s / (2 * 3.141592653589793), abs=1e-4)


def test_figures_follow_the_report_units():
    import matplotlib

    matplotlib.use("Agg")
    import numpy as np

    from flexdyn.app.plots.figures import plot_bode_nichols
    from flexdyn.app.report.units import ReportUnits, convert_figure, using
    from flexdyn.control.autopilot import PitchLoop

    resp = PitchLoop(load_vehicle("booster").autopilot).frequency_response()
    fig = plot_bode_nichols(resp)
    with using(ReportUnits("hz", "rad")):
        convert_figure(fig)
    bode, phase, nichols = fig.axes[0], fig.axes[2], fig.axes[1]
    assert bode.get_xlabel() == "frequency (Hz)" and phase.get_ylabel() == "phase (rad)"
    np.testing.assert_allclose(bode.lines[0].get_xdata(), resp.omega_rad_s / (2 * np.pi))
    np.testing.assert_allclose(phase.lines[0].get_xdata(), resp.omega_rad_s / (2 * np.pi))
    np.testing.assert_allclose(phase.lines[0].get_ydata(), np.deg2rad(resp.phase_deg))
    assert "(rad)" in nichols.get_xlabel()
    np.testing.assert_allclose(nichols.lines[0].get_xdata(), np.deg2rad(resp.phase_deg))


def test_every_exclusion_zone_on_the_nichols_chart():
    """Every -180 deg + k 360 deg the phase comes near is shaded, not only -180 deg."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from flexdyn.app.plots.figures import nichols_exclusion_zones
    from flexdyn.app.report.sections.flight import _nichols

    fig, ax = plt.subplots()
    centres = nichols_exclusion_zones(ax, np.array([-880.0, -100.0, 200.0]))
    assert centres == [-900.0, -540.0, -180.0, 180.0]  # within 30 deg of [-880, 200]
    for patch, c in zip(ax.patches, centres, strict=True):
        assert patch.get_x() + patch.get_width() / 2 == pytest.approx(c)
    plt.close(fig)
    fig = _nichols(load_vehicle("booster_flight"))
    ax = fig.axes[0]
    phases = np.concatenate([ln.get_xdata() for ln in ax.lines])
    lo, hi = phases.min() - 30, phases.max() + 30
    want = [c for c in -180.0 + 360.0 * np.arange(-10, 10) if lo <= c <= hi]
    got = sorted(p.get_x() + p.get_width() / 2 for p in ax.patches)
    assert got == pytest.approx(want) and len(want) >= 1
    plt.close(fig)


def test_legends_are_off_the_data(monkeypatch):
    """Every legend of the booster's figures lies outside every axes of its figure."""
    import matplotlib

    matplotlib.use("Agg")
    from flexdyn.app.plots import figures
    from flexdyn.app.report.sections import autopilot, blending, flight

    seen = []

    def spy(fig):
        figures.legends_off_the_data(fig)
        fig.canvas.draw()
        r = fig.canvas.get_renderer()
        for ax in fig.axes:
            leg = ax.get_legend()
            if leg is None:
                continue
            box = leg.get_window_extent(r)
            for other in fig.axes:
                assert not box.overlaps(other.get_window_extent(r)), ax.get_title()
            seen.append(ax)
        return real(fig)

    real = figures.to_svg
    for mod in (autopilot, blending, flight):
        monkeypatch.setattr(mod, "to_svg", spy)
    v = load_vehicle("booster")
    blending.blending_section(v)
    autopilot.autopilot_section(v)
    spy(flight._nichols(load_vehicle("booster_flight")))
    assert len(seen) >= 3
