r"""Parameter sweeps on Dask: engine, study registry, figures."""
