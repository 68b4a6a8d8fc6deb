"""Experiments: grids of runs from TOML files, batch execution, the results table, reports."""
