"""The output floor: what a run declares it writes, below both analysis and sinks.

results (Results), channels (the catalogue of names and units), model_info (ModelInfo),
selection (the outputs chosen by pattern), sink (the sink contract and registry), table
(Results as columns), results_file (checks of a results file read back)."""
