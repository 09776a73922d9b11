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
A sweep on a local Dask cluster
===============================

A Monte Carlo study of the pitch loop over random slope errors and gains, from
the embedded study file, run on a local Dask cluster of two worker processes
and again in this process: the two tables are identical, case for case. On a
real cluster give the scheduler's address instead (``scheduler="tcp://host:8786"``).
"""

# %%
import tempfile
from dataclasses import replace
from pathlib import Path

import numpy as np
from dask.distributed import Client, LocalCluster

import flexdyn

study, options = flexdyn.load_study()  # the embedded study of the booster
study = replace(study, n_samples=300, chunk_size=300)  # small enough for a tutorial
print(study.name, "-", study.n_chunks, "chunks")

# %%
out = Path(tempfile.mkdtemp())
with (
    LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster,
    Client(cluster) as client,
):
    result = flexdyn.run_sweep(study, out / "dask", scheduler=client)
table = flexdyn.load_results(out / "dask")
summary = flexdyn.summarize(table, study.names(), worst_by=options["worst_by"])
summary

# %%
summary.to_frame()

# %%
ax = summary.plot()

# %% [markdown]
# The same study in this process gives the same table, bit for bit (each
# chunk draws its own random numbers from the study's seed and its index):

# %%
flexdyn.run_sweep(study, out / "local")
local = flexdyn.load_results(out / "local")
same = all(np.array_equal(local[k], table[k]) for k in table)
print("identical:", same)
assert same
