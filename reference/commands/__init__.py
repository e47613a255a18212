"""The `lhref` subcommands: the outer ring that wires worlds, LLMs and algorithms.

Each module here defines ``register(subparsers)`` (its top-level command), ``register_bench(bench_subparsers)``
(its `lhref bench` entries), or both; `reference.cli` discovers them by name, so
adding a command is adding a module. Handlers take the parsed arguments and
return an exit status; they raise `CommandError` for bad input.
"""


class CommandError(Exception):
    """Bad input to a command: printed as one line on stderr, exit status 2."""
