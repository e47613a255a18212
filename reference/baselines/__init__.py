"""Baselines and ablations of TTA* Table I and Table II, one readable module each."""
