"""The one error type of the tabletop world.

Every bad argument to the DAHLIA API (DAHLIA Table I) and every bad task or seed
given to the harness raises `TabletopError` with a message that names the
argument and says what was expected. Raising it never changes the world.
"""


class TabletopError(ValueError):
    """A bad argument to the tabletop world; the world is unchanged."""
