"""Report sections: exact inertance with truncations, and the spacecraft's modes."""

from __future__ import annotations

import numpy as np

from flexdyn.app.html import figure, note, table
from flexdyn.app.plots import plot_array_mode_shapes, plot_inertance, to_svg
from flexdyn.app.vehicle import Vehicle

__all__ = ["array_modes_section", "inertance_section"]

ASSUMED = (
    "Parameter values are ASSUMED (the report's Table 1 is lost); results illustrate the "
    "method and will not reproduce the report's figures digit for digit."
)


def inertance_section(v: Vehicle) -> str:
    """|I_e(j w)| exact against 1, 2 and 5-mode truncations, with the truncation errors."""
    d = v.require_arrays()
    sc = d.spacecraft()
    c = sc.modes("constrained", n=20)
    w = np.linspace(0.005, 6.0 * c.omega_rad_s[0], 1500)
    band = w[w < 0.9 * c.omega_rad_s[0]]
    ns = [1, 2, 5, 10, 20]
    err = sc.truncation_error(c, ns, band)
    return "\n".join(
        [
            note(ASSUMED, kind="warning") if "assumed" in v.title.lower() else "",
            f"<p>Case {d.case}; rigid inertia I = {sc.rigid_inertia_kg_m2:.6g} kg m&sup2;.</p>",
            figure(
                to_svg(
                    plot_inertance(
                        sc,
                        c,
                        w,
                        [1, 2, 5],
                        title=f"{v.title}, case {d.case}",
                        unconstrained=sc.modes("unconstrained", n=20),
                    )
                ),
                "Exact inertance against truncated constrained-mode expansions; dotted: C-mode frequencies.",
            ),
            table(
                ["modes kept N", "largest relative error below the first pole"],
                [[n, float(e)] for n, e in zip(ns, err, strict=True)],
                caption="Truncation error of I_N(j w) (falls like N^-3)",
            ),
        ]
    )


def array_modes_section(v: Vehicle) -> str:
    """First ten C- and U-modes, gains, shapes; certified by argument-principle counts."""
    d = v.require_arrays()
    sc = d.spacecraft()
    c = sc.modes("constrained", n=10)
    u = sc.modes("unconstrained", n=10)
    rows = [
        [
            k + 1,
            float(c.freq_hz[k]),
            float(c.w_star[k]),
            float(c.gains[k]),
            float(u.freq_hz[k]),
            float(u.w_star[k]),
            float(u.gains[k]),
        ]
        for k in range(10)
    ]
    return "\n".join(
        [
            note(ASSUMED, kind="warning") if "assumed" in v.title.lower() else "",
            table(
                ["n", "C-mode (Hz)", "w*", "K_n", "U-mode (Hz)", "w*", "k_n"],
                rows,
                caption=f"Constrained and unconstrained modes, case {d.case} (certified complete: "
                f"{'yes' if c.certified and u.certified else 'NO'})",
            ),
            figure(
                to_svg(plot_array_mode_shapes(sc, c, u, title=f"{v.title}, case {d.case}")),
                "Mode shapes along the array.",
            ),
        ]
    )
