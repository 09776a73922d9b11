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
The pitch loop with bending modes
=================================

The booster's pitch autopilot (NASA TN D-3109, Table III) closed on the blended
attitude: its margins, Bode and Nichols charts and the root locus, first with
exact modal data (the bending modes are not seen by the loop) and then with the
error coefficients that wrong modal data leave behind.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import flexdyn

booster = flexdyn.load_vehicle("booster")
loop = flexdyn.PitchLoop(booster.autopilot)
print("stable:", loop.is_stable())
w, zeta = loop.rigid_body_mode()
print(f"closed-loop rigid-body mode {w:.4f} rad/s, damping ratio {zeta:.3f}")

# %% [markdown]
# Every gain and phase crossing, on a frequency grid fine enough for lightly
# damped bending modes:

# %%
margins = loop.margins()
margins

# %%
margins.to_frame()

# %% [markdown]
# Wrong slopes leave error coefficients ``a_j``: bending now reaches the
# feedback. Here the largest ones of a 50 % Monte Carlo on the gyro slopes.

# %%
psi = booster.modes.slopes_at(np.asarray(booster.stations_m))
nose = booster.modes.slopes_at(booster.nose_station_m)
mc = flexdyn.monte_carlo(psi, nose, n_samples=20_000, spread=0.5, seed=2)
a = mc.a[np.argmax(np.abs(mc.a[:, 0]))]
perturbed = loop.with_(error_coefficients=a)
print("error coefficients", a, "stable:", perturbed.is_stable())

# %%
response = perturbed.frequency_response()
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4), layout="constrained")
response.plot(ax=ax1)
response.plot(ax=ax2, kind="nichols")

# %% [markdown]
# The root locus over the gain multiplier, branch by branch, labelled by the
# block each branch starts from; crossings of the imaginary axis are refined.

# %%
locus = perturbed.root_locus()
locus

# %%
ax = locus.plot()

# %%
[c.to_dict() for c in locus.crossings]
