"""Validation of the plain-data arguments a plan passes to the DAHLIA API.

Each parser either returns a clean Python value or raises `TabletopError` naming
the argument, the value and what was expected; none of them touches the world.
Every number is checked before it is used: finite, within ``MAX_MAGNITUDE`` (so
no conversion can overflow), and a rotation must be normalisable and give a
finite yaw. So no NaN or infinity reaches the world from a plan's arguments.
"""

from __future__ import annotations

import math

from . import frame
from .errors import TabletopError

MAX_MAGNITUDE = 1e6  # any coordinate or quaternion component beyond this is refused (the table is 1 m wide)
MAX_NAMES = 256  # names (or keep-away targets) in one argument; a scene has a few dozen objects


def is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def short(value) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def names(arg, what: str) -> list[str]:
    """One object name or a non-empty list of names."""
    if isinstance(arg, str):
        return [arg]
    if isinstance(arg, (list, tuple)) and len(arg) > MAX_NAMES:
        raise TabletopError(f"{what} holds {len(arg)} names; at most {MAX_NAMES}")
    if isinstance(arg, (list, tuple)) and arg and all(isinstance(n, str) for n in arg):
        return list(arg)
    raise TabletopError(f"{what} must be an object name (str) or a non-empty list of names, got {short(arg)}")


def numbers(arg, what: str, lengths: tuple[int, ...]) -> list[float]:
    """A list of finite numbers of one of the allowed lengths."""
    if not isinstance(arg, (list, tuple)) or len(arg) not in lengths or not all(is_number(v) for v in arg):
        expected = " or ".join(str(n) for n in lengths)
        raise TabletopError(f"{what} must be a list of {expected} numbers, got {short(arg)}")
    values = []
    for v in arg:
        if isinstance(v, int) and abs(v) > MAX_MAGNITUDE:  # before float(), which overflows for huge ints
            raise TabletopError(f"{what} holds a number beyond {MAX_MAGNITUDE:g} in magnitude, got {short(arg)}")
        f = float(v)
        if not math.isfinite(f):
            raise TabletopError(f"{what} must hold finite numbers (no NaN or infinity), got {short(arg)}")
        if abs(f) > MAX_MAGNITUDE:
            raise TabletopError(f"{what} holds a number beyond {MAX_MAGNITUDE:g} in magnitude, got {short(arg)}")
        values.append(f)
    return values


def table_xy(arg, what: str) -> tuple[float, float]:
    """A position [x, y] or [x, y, z] on the table (z is accepted and ignored)."""
    values = numbers(arg, what, (2, 3))
    x, y = values[0], values[1]
    if not frame.on_table(x, y):
        raise TabletopError(
            f"{what} {short(arg)} is off the table: x must be in [{frame.X_MIN}, {frame.X_MAX}], "
            f"y in [{frame.Y_MIN}, {frame.Y_MAX}]")
    return x, y


def is_pose(arg) -> bool:
    return (isinstance(arg, (list, tuple)) and len(arg) == 2
            and all(isinstance(part, (list, tuple)) for part in arg) and len(arg[1]) == 4)


def pose(arg, what: str) -> tuple[float, float, float]:
    """[x, y], [x, y, z] or [[x, y, z], [qx, qy, qz, qw]] -> (x, y, yaw); no rotation means yaw 0."""
    if is_pose(arg):
        x, y = table_xy(arg[0], f"{what} position")
        quat = numbers(arg[1], f"{what} rotation", (4,))
        norm = math.hypot(*quat)
        if norm < 1e-9:
            raise TabletopError(f"{what} rotation {short(arg[1])} is not a rotation (zero quaternion)")
        yaw = frame.quat_to_yaw([q / norm for q in quat])
        if not math.isfinite(yaw):
            raise TabletopError(f"{what} rotation {short(arg[1])} has no finite yaw")
        return x, y, yaw
    x, y = table_xy(arg, what)
    return x, y, 0.0


def area(arg, what: str) -> tuple[float, float, float, float]:
    """[x_min, y_min, x_max, y_max] (DAHLIA Appendix A's area boxes), cut to the table; never empty."""
    x_min, y_min, x_max, y_max = numbers(arg, what, (4,))
    if not (x_min < x_max and y_min < y_max):
        raise TabletopError(f"{what} {short(arg)} is empty: need x_min < x_max and y_min < y_max")
    cut = (max(x_min, frame.X_MIN), max(y_min, frame.Y_MIN), min(x_max, frame.X_MAX), min(y_max, frame.Y_MAX))
    if not (cut[0] < cut[2] and cut[1] < cut[3]):
        raise TabletopError(f"{what} {short(arg)} does not overlap the table")
    return cut


def unit_position(arg, what: str) -> list[float]:
    """Normalized [u, v] (or [u, v, z]) with u, v in [0, 1]."""
    values = numbers(arg, what, (2, 3))
    if not (0.0 <= values[0] <= 1.0 and 0.0 <= values[1] <= 1.0):
        raise TabletopError(f"{what} {short(arg)} is not normalized: both coordinates must be in [0, 1]")
    return values
