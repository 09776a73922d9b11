"""Studies at scale: Monte Carlo and grids, in batched chunks, on local processes or a Dask cluster."""
