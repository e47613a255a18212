"""Golden-vector suites: each module lists SUITES (see reference.golden)."""
