"""The LoHoRavens workspace frame, sizes, colours and areas.

LoHoRavens (and DAHLIA's prompt, Appendix A): x in [0.25, 0.75], y in [-0.5, 0.5]
metres; front x+, rear x-, left y-, right y+, top z+. Quadrant "areas" split the
table at x = 0.5 and y = 0 (the "top" half is the rear, small x).
"""

from __future__ import annotations

import math

X_MIN, X_MAX = 0.25, 0.75
Y_MIN, Y_MAX = -0.5, 0.5

SMALL_BLOCK = 0.04
BIG_BLOCK = 0.06
ZONE_SIZE = 0.10
BOWL_SIZE = 0.12
BALL_SIZE = 0.04
CLOTH_SIZE = 0.07
BASKET_SIZE = 0.13

# Heights used for z: blocks are cubes; a bowl's floor lifts what it holds.
BOWL_FLOOR = 0.005
BOWL_HEIGHT = 0.03
BASKET_HEIGHT = 0.08
CLOTH_THICKNESS = 0.002
FIXTURE_HEIGHT = 0.02

# LoHoRavens' colour names (utils.COLORS) with their RGB, in a fixed order.
COLORS: dict[str, tuple[int, int, int]] = {
    "blue": (78, 121, 167),
    "red": (255, 87, 89),
    "green": (89, 169, 79),
    "orange": (242, 142, 43),
    "yellow": (237, 201, 72),
    "purple": (176, 122, 161),
    "pink": (255, 157, 167),
    "cyan": (118, 183, 178),
    "brown": (156, 117, 95),
    "gray": (186, 176, 172),
    "white": (245, 245, 245),
}
WARM_COLORS = ("red", "orange", "yellow", "pink", "brown")
COOL_COLORS = ("blue", "green", "purple", "cyan")
BLOCK_COLORS = ("blue", "red", "green", "orange", "yellow", "purple", "pink", "cyan")
ZONE_COLORS = BLOCK_COLORS + ("brown", "gray")

# Quadrants as [x_min, y_min, x_max, y_max] (the format of DAHLIA's area boxes).
AREAS: dict[str, tuple[float, float, float, float]] = {
    "top left": (0.25, -0.5, 0.5, 0.0),
    "top right": (0.25, 0.0, 0.5, 0.5),
    "bottom left": (0.5, -0.5, 0.75, 0.0),
    "bottom right": (0.5, 0.0, 0.75, 0.5),
}


def on_table(x: float, y: float, margin: float = 0.0) -> bool:
    """True when (x, y) lies in the workspace (closed bounds), at least `margin` inside its edges."""
    return X_MIN + margin <= x <= X_MAX - margin and Y_MIN + margin <= y <= Y_MAX - margin


def finite(*values: float) -> bool:
    return all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in values)


def denormalize_xy(u: float, v: float) -> tuple[float, float]:
    """Map normalized (u, v) in [0, 1]^2 linearly onto the workspace (u -> x, v -> y)."""
    return X_MIN + u * (X_MAX - X_MIN), Y_MIN + v * (Y_MAX - Y_MIN)


def yaw_to_quat(yaw: float) -> list[float]:
    """A rotation about z+ as a PyBullet-order quaternion [x, y, z, w]."""
    return [0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0)]


def quat_to_yaw(q: list[float]) -> float:
    """The yaw of a quaternion [x, y, z, w] (roll and pitch are ignored on a table)."""
    x, y, z, w = q
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def wrap_angle(a: float) -> float:
    """Wrap an angle into [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi
