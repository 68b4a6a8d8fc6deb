"""Bundled optimality-gap experiment files (``mjsearch experiment gap NAME``)."""
