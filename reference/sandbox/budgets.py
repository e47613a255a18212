"""Every limit of one plan run (docs/sandbox.md, "Budgets"): the interpreter's counts and sizes, the
plan process's OS limits, the host's deadline and the LMPs' LLM budget."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Budgets:
    steps: int = 200_000  # interpreter steps (every evaluated node)
    actions: int = 200  # calls of action callables (e.g. put_first_on_second)
    recursion: int = 40  # plan call depth
    sequence: int = 100_000  # elements of one str / list / tuple / dict / set / range
    int_bits: int = 4096  # bits of one integer
    printed: int = 20_000  # characters of captured print output
    code_chars: int = 50_000  # size of the plan text
    seconds: float = 10.0  # wall clock: the parent kills the plan's process group at this limit
    host_cpu_seconds: float = 2.0  # CPU the host spends on the plan: checking it, its messages, its calls
    cpu_seconds: int = 10  # RLIMIT_CPU of the plan's process
    memory_bytes: int = 1 << 30  # RLIMIT_AS of the plan's process (address space)
    result_bytes: int = 1_000_000  # any one message from the plan's process: its result, one call's arguments
    output_bytes: int = 4_096  # the plan process's own stdout/stderr kept (as data, never on the host's streams)
    llm_calls: int = 50  # LLM requests the plan may cause: its LMP calls and the generation of its helpers
    llm_prompt_chars: int = 500_000  # prompt characters of those requests
    helpers: int = 10  # helpers generated for one plan (DAHLIA's parse_function), one LLM request each
