"""The outer ring's wiring: concrete worlds and LLMs adapted to the algorithms' protocols.

Only the command line, the golden-vector suites and the benchmarks import this package; the
algorithm modules of `reference` never do.
"""
