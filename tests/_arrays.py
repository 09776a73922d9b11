"""Shared test data for the six-DOF tests: one membrane array (SI) and the usual axes."""

from __future__ import annotations

import numpy as np

from flexdyn import MembraneArray

#: A Hermes-sized array (about 1.3 m x 7.3 m, 44 N): rigid root, boom torsion spring.
ARRAY = MembraneArray(
    tension_n=44.48,
    area_density_kg_m2=0.034,
    width_m=1.2954,
    length_m=7.3152,
    tip_mass_kg=1.0216,
    tip_spring_nm_rad=0.03,
)
#: The port axes of an array along the hub's -y (half a turn about z).
SOUTH = np.diag([-1.0, -1.0, 1.0])
#: A port's +x along the hub's +z (a boom pointing up).
BOOM_UP = np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])
