"""Results that show themselves (issue 15, item 2): repr, HTML, DataFrame, plot.

Each law is checked against the result's own arrays (the table is the data, not a
rounded copy of it) and, for the figures, against what was drawn.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import control
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest

import flexdyn
from flexdyn.display import HTML_ROWS, Displayable

BOOSTER = flexdyn.load_vehicle("booster")
PSI = BOOSTER.modes.slopes_at(np.asarray(BOOSTER.stations_m))
NOSE = BOOSTER.modes.slopes_at(BOOSTER.nose_station_m)


@pytest.fixture(scope="module")
def results() -> dict[str, Displayable]:
    loop = flexdyn.PitchLoop(BOOSTER.autopilot, error_coefficients=(-0.11, 0.14))
    hermes = flexdyn.load_vehicle("hermes").arrays
    sc = hermes.spacecraft()
    law = flexdyn.FeedbackLaw.delayed(0.0, 1.0)
    tip = flexdyn.Accelerometer(hermes.array.width_m / 2, hermes.array.length_m)
    table = {
        "case": np.arange(200),
        "m_display_bound": np.linspace(0.0, 1.0, 200),
        "m_stable": (np.arange(200) % 10 != 0).astype(float),
        "error": np.array([""] * 200),
    }
    plant = flexdyn.ModalPlant.from_spacecraft(sc, 2, accel_xy_m=hermes.accelerometer_xy_m)
    params = flexdyn.AttitudeParameters(57.2958, 0.25, 2.5, 105.0, 10.0, 0.05, 127.0, 0.0542327)
    return {
        "processing": flexdyn.gyro_processing(PSI),
        "processing batch": flexdyn.gyro_processing(np.broadcast_to(PSI, (50, 3, 2))),
        "grouped table": flexdyn.grouped_table(PSI, NOSE),
        "monte carlo": flexdyn.monte_carlo(PSI, NOSE, n_samples=500, seed=3),
        "worst case": flexdyn.worst_case(PSI, NOSE),
        "margins": loop.margins(),
        "frequency response": loop.frequency_response(),
        "root locus": loop.root_locus(x_max=5.0),
        "modes": sc.modes("unconstrained", n=4),
        "track": flexdyn.track_modes(
            flexdyn.ModifiedSpacecraft(sc, tip, law), np.linspace(-20, 20, 9), n_modes=2
        ),
        "simulation": flexdyn.simulate(plant, params, flexdyn.SimulationSettings(duration_s=20.0)),
        "sweep": flexdyn.summarize(table, []),
    }


NAMES = [
    "processing",
    "processing batch",
    "grouped table",
    "monte carlo",
    "worst case",
    "margins",
    "frequency response",
    "root locus",
    "modes",
    "track",
    "simulation",
    "sweep",
]


@pytest.mark.parametrize("name", NAMES)
def test_repr_is_one_short_line(results, name):
    r = results[name]
    text = repr(r)
    assert "\n" not in text and len(text) < 300, text
    assert text.startswith(f"<{type(r).__name__}: ")


@pytest.mark.parametrize("name", NAMES)
def test_html_is_a_table_cut_at_twenty_rows(results, name):
    r = results[name]
    html = r._repr_html_()
    frame = r.to_frame()
    assert isinstance(frame, pd.DataFrame)
    rows = html.count("<tr>") - 1  # header row
    assert rows == min(len(frame), HTML_ROWS)
    assert ("more rows" in html) == (len(frame) > HTML_ROWS)
    for column in frame.columns:
        assert f"<th>{column}</th>" in html


@pytest.mark.parametrize("name", NAMES)
def test_plot_draws_on_the_given_axes_and_returns_it(results, name):
    fig, ax = plt.subplots()
    try:
        assert results[name].plot(ax=ax) is ax
        assert ax.has_data()
    finally:
        plt.close(fig)


def test_plot_without_axes_makes_a_figure(results):
    ax = results["modes"].plot()
    try:
        assert ax.has_data() and len(ax.figure.axes) == 1
    finally:
        plt.close(ax.figure)


def test_frames_hold_the_results_own_numbers(results):
    m = results["modes"]
    f = m.to_frame()
    np.testing.assert_array_equal(f["freq_hz"], m.freq_hz)
    np.testing.assert_array_equal(f["root"], m.roots)
    loc = results["root locus"]
    f = loc.to_frame()
    np.testing.assert_array_equal(f["gain"], loc.gains)
    assert len(f.columns) == 1 + len(loc.labels)
    np.testing.assert_array_equal(f[f"4: {loc.labels[4]}"], loc.roots[:, 4])
    t = results["grouped table"]
    f = t.to_frame()
    assert len(f) == len(t.groups) * t.levels_percent.size
    g, lv = 7, 3
    row = f.iloc[g * t.levels_percent.size + lv]
    assert row["group"] == t.groups[g].label and row["level_percent"] == t.levels_percent[lv]
    assert row["display_2"] == t.display[g, lv, 1]
    pf = results["processing"]
    f = pf.to_frame()
    np.testing.assert_array_equal(f.iloc[0, 1:].to_numpy(float), pf.weights)
    assert np.isclose(pf.weights.sum(), 1.0)  # the law the weights obey, through the table


def test_sweep_summary_frame_against_numpy(results):
    f = results["sweep"].to_frame().set_index("metric")
    v = np.linspace(0.0, 1.0, 200)
    assert f.loc["display_bound", "p95"] == pytest.approx(np.percentile(v, 95))
    assert f.loc["display_bound", "max"] == 1.0


def test_margins_frame_and_python_control_agree(results):
    """The margins table against python-control's own stability margins of the same loop."""
    loop = flexdyn.PitchLoop(BOOSTER.autopilot)
    f = loop.margins().to_frame()
    _, pm, _, wcp = control.margin(loop.open_loop())
    gain = f[f.crossing == "gain"]
    assert gain["phase_margin_deg"].iloc[0] == pytest.approx(pm, rel=1e-4)
    assert gain["omega_rad_s"].iloc[0] == pytest.approx(wcp, rel=1e-4)


def test_bode_and_nichols_draw_the_loop_response(results):
    fr = results["frequency response"]
    loop = flexdyn.PitchLoop(BOOSTER.autopilot, error_coefficients=(-0.11, 0.14))
    ref = control.frequency_response(loop.open_loop(), fr.omega_rad_s)
    np.testing.assert_allclose(np.abs(fr.response), np.abs(ref.complex), rtol=1e-9)
    _, ax = plt.subplots()
    fr.plot(ax=ax)
    line = ax.get_lines()[0]
    np.testing.assert_allclose(line.get_ydata(), 20 * np.log10(np.abs(ref.complex)), rtol=1e-9)
    ax2 = fr.plot(kind="nichols")
    x, y = ax2.get_lines()[0].get_data()
    np.testing.assert_allclose(y, fr.magnitude_db)
    np.testing.assert_allclose(x, fr.phase_deg)
    plt.close("all")
    with pytest.raises(flexdyn.InputError, match="kind"):
        fr.plot(kind="polar")


def test_a_result_without_a_table_says_so():
    class Plain(Displayable):
        def _summary(self) -> str:
            return "nothing"

    assert repr(Plain()) == "<Plain: nothing>"
    assert "<table>" not in Plain()._repr_html_()
    with pytest.raises(TypeError, match="not a table"):
        Plain().to_frame()
    with pytest.raises(TypeError, match="no figure"):
        Plain().plot()


def test_spacecraft_frequency_response_is_named_and_bode_plots(results):
    sc = flexdyn.load_vehicle("hermes").arrays.spacecraft()
    w = np.logspace(-1, 1, 50)
    frd = sc.frequency_response(w)
    assert frd.name == "inertance" and frd.input_labels == ["hub_accel"]
    np.testing.assert_allclose(frd.complex.ravel(), sc.inertance(1j * w))
    control.bode_plot(frd)
    plt.close("all")


@pytest.mark.parametrize("name", NAMES)
def test_to_dict_is_json_ready(results, name):
    import json

    d = results[name].to_dict()
    json.loads(json.dumps(d, allow_nan=True))  # plain numbers, lists and strings only
    assert isinstance(d, dict) and d
