"""Figures drawn from analysis results (the analyses never import matplotlib).

Every function takes a result object and returns a matplotlib ``Figure``;
:func:`save` writes it atomically, :func:`to_svg` returns it as SVG text for
the HTML report.
"""

from __future__ import annotations

import io
import os
import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from flexdyn.sim.extraction import ExtractionComparison

__all__ = ["plot_extraction", "save", "to_svg"]


def save(fig: Figure, path: str | os.PathLike[str]) -> Path:
    """Write ``fig`` to ``path`` (format from the suffix) via a temporary file; close it."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = target.with_name(".part-" + target.name)
    fmt = target.suffix.lstrip(".") or "png"
    fig.savefig(tmp, format=fmt, dpi=120, bbox_inches="tight")
    plt.close(fig)
    tmp.replace(target)
    return target


def to_svg(fig: Figure) -> str:
    """The figure as inline SVG text (closes it)."""
    buf = io.StringIO()
    fig.savefig(buf, format="svg", bbox_inches="tight")
    plt.close(fig)
    text = buf.getvalue()
    text = re.sub(r"<metadata>.*?</metadata>", "", text, flags=re.S)  # RDF boilerplate
    return text[text.index("<svg") :]


def plot_extraction(result: ExtractionComparison) -> Figure:
    """Blended against single and filtered gyro attitude: time histories and frequency sweep."""
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    deg = np.rad2deg
    ax1.plot(result.t_s, deg(result.rigid_rad), "k", lw=2.5, label="rigid attitude (truth)")
    styles = {"blended": "C0--", "single gyro": "C1", "filtered gyro": "C3"}
    for name, est in result.estimates_rad.items():
        label = name
        if name == "single gyro":
            label = f"single gyro at {result.single_station_m:g} m"
        ax1.plot(result.t_s, deg(est), styles[name], lw=1.3, label=label)
    ax1.set_xlabel("time (s)")
    ax1.set_ylabel("pitch attitude (deg)")
    ax1.set_title(f"bending mode 1 at {result.bending_freq_rad_s:.3f} rad/s = rigid-body frequency")
    ax1.legend(fontsize=8, loc="upper right")
    ax1.grid(alpha=0.3)
    floor = 1e-18
    for name, rms in result.sweep_rms_rad.items():
        ax2.loglog(result.sweep_ratio, np.maximum(deg(rms), floor), styles[name], label=name)
    ax2.axvline(1.0, color="grey", ls=":", lw=1)
    ax2.set_xlabel("first bending frequency / rigid-body frequency")
    ax2.set_ylabel("RMS attitude error (deg)")
    ax2.set_title("error versus bending frequency")
    ax2.legend(fontsize=8)
    ax2.grid(alpha=0.3, which="both")
    fig.suptitle(
        "Rigid-attitude extraction, gyros at "
        + ", ".join(f"{x:g}" for x in result.stations_m)
        + " m"
    )
    fig.tight_layout()
    return fig
