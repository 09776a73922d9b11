"""What ``[settings.<analysis>]`` tables of a vehicle file may hold: keys, kinds, units, ranges."""

from __future__ import annotations

__all__ = ["SETTINGS", "SETTING_RANGES"]

#: Per analysis: key -> (kind, dimension); kind is "int", "float" or "list".
SETTINGS: dict[str, dict[str, tuple[str, str]]] = {
    "modal_errors": {
        "levels_percent": ("list", ""),
        "samples": ("int", ""),
        "spread": ("float", ""),
    },
    "autopilot": {"x_max": ("float", ""), "level_percent": ("float", "")},
    "array_modes": {"n": ("int", "")},
    "modification": {
        "gain_min": ("float", "[mass]*[length]"),
        "gain_max": ("float", "[mass]*[length]"),
        "n_gains": ("int", ""),
        "delays": ("list", "[time]"),
    },
    "beam_modes": {},
    "blending": {},
    "inertance": {"n_modes": ("int", "")},
    "attitude": {},
    "simulation": {},
    "sweeps": {"samples": ("int", "")},
    "flight": {"dispersions": ("int", ""), "maxiter": ("int", "")},
    "spacecraft": {"modes": ("int", ""), "fit": ("int", "")},
}

#: Allowed range of each setting (inclusive), as the command-line options have.
SETTING_RANGES: dict[str, tuple[float, float]] = {
    "samples": (1, 10_000_000),
    "spread": (1e-9, 0.99),
    "levels_percent": (-99.999, 1000),
    "x_max": (1, 1e6),
    "level_percent": (-99.999, 1000),
    "n": (1, 5000),
    "gain_min": (-1e9, 1e9),
    "gain_max": (-1e9, 1e9),
    "n_gains": (1, 2000),
    "delays": (0, 1e4),
    "n_modes": (1, 5000),
    "dispersions": (0, 10_000),
    "maxiter": (0, 1000),
    "modes": (1, 2000),
    "fit": (1, 500),
}
