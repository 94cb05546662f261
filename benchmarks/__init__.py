"""Benchmarks (`make bench`): ratios measured side by side in one run, written to reports/bench.md."""
