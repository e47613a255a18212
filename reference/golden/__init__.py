"""Golden vectors: the language-neutral contract a port checks itself against (fixtures/golden/README.md).

    vectors.py     the case format: suites, cases, canonical JSON, `regen`, `check`, `run_input`
    tools.py       for porters: random valid inputs (`generate`) and a language-neutral `compare`
    suites/        the generators, one module per part of the spec (each lists ``SUITES``)
    strategies.py  hypothesis strategies for property tests of the spec or of a port (the ``test`` extra)
    conform.py     `lhref golden conform`: every vector, generated and hostile input through a port, and its report;
                   made of port.py (running the port's program), hostile.py (the hostile inputs),
                   invariants.py (the papers' properties of any answer) and shrink.py (a delta debugger)

The vector format's names are importable from here: ``from reference import golden; golden.check()``.
"""

from reference.golden.vectors import (CASE_FIELDS, DEFAULT_DIR, DOMAIN_SPEC, FORMAT, Case, CaseError, CheckResult, Suite,
                                      all_suites, canonical_json, case_document, check, compact_json,
                                      expected_output, first_difference, is_error, regen, run_input, same_output,
                                      with_domain_errors)

__all__ = ["CASE_FIELDS", "DEFAULT_DIR", "DOMAIN_SPEC", "FORMAT", "Case", "CaseError", "CheckResult", "Suite",
           "all_suites", "canonical_json", "case_document", "check", "compact_json", "expected_output",
           "first_difference", "is_error", "regen", "run_input", "same_output", "with_domain_errors"]
