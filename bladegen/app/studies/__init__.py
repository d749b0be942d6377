"""Studies over many designs: the [optimise]/[sweep] specs, design variables, objectives, optimisers, one candidate's evaluation and the Dask executor."""
