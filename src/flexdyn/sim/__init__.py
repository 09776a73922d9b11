"""Time-domain studies: synthesized sensor signals and sampled-data simulation."""
