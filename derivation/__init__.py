"""Symbolic derivation (sympy): collision rule, Gaussian-moment engine, evolution equations,
relations, the paper's printed formulas (kept apart, compare only) and the emitter.

This is the only package that imports sympy.  `python -m derivation` writes generated/.
"""
