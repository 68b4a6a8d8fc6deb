"""Bundled experiment files (TOML), read by ``mjsearch.experiments.spec``."""
