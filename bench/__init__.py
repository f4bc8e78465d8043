"""Benchmarks: each script prints figures and ratios against a baseline run in the same process."""
