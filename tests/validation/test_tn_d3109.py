"""Validation against NASA TN D-3109 (Howard, 1965) as restated in docs/theory/rigid-body-extraction.md.

Sources: theory §10 (recomputed Tables II/IV, Monte Carlo), §11.3-11.5 (pitch loop,
closed-loop results with the reconstructed element forms). Tolerances are those
of the printed figures.
"""

from __future__ import annotations

import numpy as np
import pytest

from flexdyn.control.bending_stability import batch_stability
from flexdyn.sensing.modal_errors import REPORT_GROUPS, SlopeGroup, grouped_table


@pytest.fixture(scope="module")
def fine_table(booster):
    """The report's 24 groups at every whole percent from -50 to +50 (0 excluded)."""
    m = booster.modes
    levels = np.arange(-50.0, 51.0)
    levels = levels[levels != 0]
    groups = [SlopeGroup.parse(g) for g in REPORT_GROUPS]
    table = grouped_table(
        m.slopes_at(booster.stations_m),
        m.slopes_at(booster.nose_station_m),
        levels_percent=levels,
        groups=groups,
    )
    return table, batch_stability(booster.autopilot, table.a)


def test_ten_percent_errors_never_destabilise(fine_table):
    """§11.5: over all 24 groups at +-10 % every root stays in the left half-plane; the least
    stable case is psi31 psi12 at -10 % with max Re = -0.008."""
    table, st = fine_table
    lv = list(table.levels_percent)
    cols = [lv.index(-10.0), lv.index(10.0)]
    assert st.stable[:, cols].all()
    worst = np.unravel_index(int(np.argmax(st.max_real[:, cols])), (len(table.groups), 2))
    assert (
        table.groups[worst[0]].label == "psi31 psi12"
        and table.levels_percent[cols[worst[1]]] == -10
    )
    assert st.max_real[:, cols].max() == pytest.approx(-0.008, abs=5e-4)


def test_smallest_destabilising_error_and_count(fine_table):
    """§11.5: the smallest uniform error that destabilises a tabulated group is 14 %
    (psi31 psi12, -14 %, mode 1); within +-50 %, 14 of the 48 group/sign cases become
    unstable at nominal gain, all in mode 1; mode 2 never does."""
    table, st = fine_table
    levels = table.levels_percent
    unstable_cases = []
    for g, group in enumerate(table.groups):
        for sign in (-1.0, 1.0):
            sel = np.sign(levels) == sign
            bad = ~st.stable[g, sel]
            if bad.any():
                unstable_cases.append((float(np.abs(levels[sel][bad]).min()), group.label, sign))
    assert len(unstable_cases) == 14
    assert min(unstable_cases) == (14.0, "psi31 psi12", -1.0)
    assert np.all(st.mode_real[..., 1] < 0)
    assert np.all((st.mode_real[..., 0] > 0) == ~st.stable)


def test_group_sign_verdicts(fine_table):
    """§11.5 table: psi11 psi22 at + errors: mode 1 unstable from about +18 %; psi11 psi12 at
    + errors: mode 1 reaches the axis at +20 %; psi11 psi12 at - errors: both modes more damped."""
    table, st = fine_table
    lv = table.levels_percent

    def first_unstable(label, sign):
        g = table.groups.index(SlopeGroup.parse(label))
        sel = np.sign(lv) == sign
        bad = st.mode_real[g, sel, 0] > 0
        return float(np.abs(lv[sel][bad]).min()) if bad.any() else np.inf

    assert first_unstable("psi11 psi22", 1) in (18.0, 19.0)
    assert first_unstable("psi11 psi12", 1) in (20.0, 21.0)
    g = table.groups.index(SlopeGroup.parse("psi11 psi12"))
    neg = lv < 0
    nominal = np.array([-0.005 * 5.039, -0.005 * 11.99])
    assert np.all(st.mode_real[g, neg] < nominal)
    g2 = table.groups.index(SlopeGroup.parse("psi11 psi22"))
    at50 = list(lv).index(-50.0)
    assert st.mode_real[g2, at50, 1] == pytest.approx(-0.030, abs=0.003)  # -0.060 -> -0.030


def test_positive_coefficient_stabilises(booster):
    """§11.4: a_j > 0 adds damping, a_j < 0 removes it (rule from Im T0 < 0)."""
    st = batch_stability(
        booster.autopilot, np.array([[0.003, 0.0], [-0.003, 0.0], [0.0, 0.01], [0.0, -0.01]])
    )
    base = [-0.005 * 5.039, -0.005 * 11.99]
    assert st.mode_real[0, 0] < base[0] < st.mode_real[1, 0]
    assert st.mode_real[2, 1] < base[1] < st.mode_real[3, 1]
