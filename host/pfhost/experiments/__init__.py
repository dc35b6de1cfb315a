"""Experiments: the resumable sweeps (locally or on Dask), the benchmarks, statistics and plots."""
