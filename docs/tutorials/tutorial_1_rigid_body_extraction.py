# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
"""
Rigid-body extraction on the TN D-3109 booster
==============================================

From the vehicle file to the processing functions and the grouped error table
(NASA TN D-3109, Howard 1965). Three gyros at three stations see the rigid pitch
attitude plus the bending slopes there; blended with the right weights, the two
bending modes cancel exactly, whatever their frequencies.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import flexdyn

booster = flexdyn.load_vehicle("booster")  # the embedded reference vehicle (a TOML file)
booster.title, booster.stations_m

# %% [markdown]
# The modal data: mode shapes and slopes tabulated along the vehicle, a
# :class:`~flexdyn.structures.modal.ModalModel`. The gyros sit at ``booster.stations_m``.

# %%
modes = booster.modes
psi = modes.slopes_at(np.asarray(booster.stations_m))  # slopes at the gyros, 1/m
psi

# %% [markdown]
# Processing functions
# --------------------
#
# The weights ``P_i`` solve ``sum P_i = 1`` (rigid attitude passes) and
# ``sum P_i psi_ij = 0`` for every mode ``j`` (bending rejected). The result
# shows itself: a one-line summary, and in a notebook a table.

# %%
pf = flexdyn.gyro_processing(psi)
pf

# %%
weights = pf.weights
print("weights sum to", weights.sum(), "; bending seen by the blend:", weights @ psi)
assert np.isclose(weights.sum(), 1.0) and np.allclose(weights @ psi, 0.0, atol=1e-12)

# %%
pf.to_frame()

# %%
ax = pf.plot()

# %% [markdown]
# Wrong modal data
# ----------------
#
# If the slopes used to compute the weights are wrong, bending leaks into the
# blended attitude. The grouped table gives the display-error coefficient
# (rad of blended-attitude error per rad of nose bending) for every group of
# slopes in error by a common percentage.

# %%
nose = modes.slopes_at(booster.nose_station_m)
table = flexdyn.grouped_table(psi, nose)
table

# %%
table.to_frame().head()

# %%
fig, ax = plt.subplots(figsize=(6, 7), layout="constrained")
table.plot(ax=ax)

# %% [markdown]
# A million random slope errors of up to 50 % in one batched call, and the
# exact worst case over the same box:

# %%
mc = flexdyn.monte_carlo(psi, nose, n_samples=200_000, spread=0.5, seed=1)
wc = flexdyn.worst_case(psi, nose, lower=-0.5, upper=0.5)
mc, wc
