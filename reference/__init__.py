"""Reference implementation of TTA* and DAHLIA (see README.md and docs/index.md).

The algorithm modules in this package import only the standard library and each
other; worlds and LLMs reach them as arguments (see docs/index.md).
"""

__version__ = "0.1.0"
