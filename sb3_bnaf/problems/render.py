"""Pictures of a problem's state, for ``ControlProblemEnv.render()`` (``render_mode="rgb_array"``).

Frames are drawn with plain numpy on a fixed canvas: no plotting library, no fonts, so a frame
takes about a millisecond and is bit-for-bit deterministic (the RL Zoo's video recorder calls
``render()`` at every step). Each kind of problem gets a fixed view, so that the frames of an
episode line up into a video; a point that leaves the view is drawn at its edge.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from sb3_bnaf.problems.problem import ControlAffineProblem

Color = tuple[int, int, int]

BACKGROUND: Color = (255, 255, 255)
GRID: Color = (232, 232, 232)
AXIS: Color = (160, 160, 160)
TARGET: Color = (46, 160, 67)
STATE: Color = (31, 119, 180)
ACCENT: Color = (214, 39, 40)
INK: Color = (30, 30, 30)

# A 3 x 5 bitmap font for the time label ("t = 1.23"): rows top to bottom, "#" is ink.
_GLYPHS: dict[str, str] = {
    "0": "###/#.#/#.#/#.#/###",
    "1": ".#./##./.#./.#./###",
    "2": "###/..#/###/#../###",
    "3": "###/..#/.##/..#/###",
    "4": "#.#/#.#/###/..#/..#",
    "5": "###/#../###/..#/###",
    "6": "###/#../###/#.#/###",
    "7": "###/..#/.#./.#./.#.",
    "8": "###/#.#/###/#.#/###",
    "9": "###/#.#/###/..#/###",
    ".": ".../.../.../.../.#.",
    "-": ".../.../###/.../...",
    "=": ".../###/.../###/...",
    "t": ".#./###/.#./.#./.##",
    " ": ".../.../.../.../...",
}
_GLYPH_BITMAPS = {
    char: np.array([[c == "#" for c in row] for row in rows.split("/")], dtype=bool) for char, rows in _GLYPHS.items()
}


class Canvas:
    """An RGB image with a world coordinate system (y up) and a few filled primitives.

    Parameters
    ----------
    size:
        Width and height of the image in pixels.
    view:
        ``(xmin, xmax, ymin, ymax)``: the square region of the world the image shows.
    """

    def __init__(self, size: int, view: tuple[float, float, float, float]) -> None:
        self.size = size
        self.image = np.empty((size, size, 3), dtype=np.uint8)
        self.image[...] = BACKGROUND
        self.xmin, xmax, self.ymin, ymax = view
        self.scale_x = size / (xmax - self.xmin)
        self.scale_y = size / (ymax - self.ymin)
        self.view = view

    # ------------------------------------------------------------ coordinates
    def to_pixel(self, x: float, y: float) -> tuple[float, float]:
        """Pixel coordinates (column, row) of the world point (x, y)."""
        return (x - self.xmin) * self.scale_x, self.size - (y - self.ymin) * self.scale_y

    def clamp(self, x: float, y: float, margin: float = 0.0) -> tuple[float, float]:
        """The world point (x, y) moved into the view (minus ``margin`` world units) if outside."""
        xmin, xmax, ymin, ymax = self.view
        return min(max(x, xmin + margin), xmax - margin), min(max(y, ymin + margin), ymax - margin)

    def _window(self, cols: tuple[float, float], rows: tuple[float, float]) -> tuple[slice, slice, np.ndarray, np.ndarray]:
        """The pixel window covering a bounding box (clipped to the image) and its pixel centres."""
        c0, c1 = max(0, math.floor(cols[0])), min(self.size, math.ceil(cols[1]) + 1)
        r0, r1 = max(0, math.floor(rows[0])), min(self.size, math.ceil(rows[1]) + 1)
        c1, r1 = max(c0, c1), max(r0, r1)
        cc = np.arange(c0, c1, dtype=np.float64)[None, :] + 0.5
        rr = np.arange(r0, r1, dtype=np.float64)[:, None] + 0.5
        return slice(r0, r1), slice(c0, c1), cc, rr

    def _paint(self, rows: slice, cols: slice, mask: np.ndarray, color: Color) -> None:
        self.image[rows, cols][mask] = color

    # ------------------------------------------------------------- primitives
    def disc(self, x: float, y: float, radius_px: float, color: Color) -> None:
        """A filled disc of ``radius_px`` pixels centred at the world point (x, y)."""
        pc, pr = self.to_pixel(x, y)
        rows, cols, cc, rr = self._window((pc - radius_px, pc + radius_px), (pr - radius_px, pr + radius_px))
        self._paint(rows, cols, (cc - pc) ** 2 + (rr - pr) ** 2 <= radius_px**2, color)

    def ring(self, x: float, y: float, radius_px: float, width_px: float, color: Color) -> None:
        """A circle outline of ``radius_px`` pixels and line width ``width_px``."""
        pc, pr = self.to_pixel(x, y)
        outer = radius_px + width_px / 2
        rows, cols, cc, rr = self._window((pc - outer, pc + outer), (pr - outer, pr + outer))
        distance = np.sqrt((cc - pc) ** 2 + (rr - pr) ** 2)
        self._paint(rows, cols, np.abs(distance - radius_px) <= width_px / 2, color)

    def line(self, x0: float, y0: float, x1: float, y1: float, width_px: float, color: Color) -> None:
        """A segment between two world points, ``width_px`` pixels thick, with round caps."""
        a, b = np.array(self.to_pixel(x0, y0)), np.array(self.to_pixel(x1, y1))
        half = width_px / 2
        rows, cols, cc, rr = self._window(
            (min(a[0], b[0]) - half, max(a[0], b[0]) + half), (min(a[1], b[1]) - half, max(a[1], b[1]) + half)
        )
        d = b - a
        length2 = float(d @ d)
        # Distance from each pixel centre to the segment: project onto it, clamp to the ends.
        s = np.zeros(1) if length2 == 0 else np.clip(((cc - a[0]) * d[0] + (rr - a[1]) * d[1]) / length2, 0.0, 1.0)
        distance2 = (cc - a[0] - s * d[0]) ** 2 + (rr - a[1] - s * d[1]) ** 2
        self._paint(rows, cols, distance2 <= half**2, color)

    def polyline(self, points: Sequence[tuple[float, float]], width_px: float, color: Color) -> None:
        """Consecutive segments through world points."""
        for (x0, y0), (x1, y1) in itertools.pairwise(points):
            self.line(x0, y0, x1, y1, width_px, color)

    def polygon(self, points: Sequence[tuple[float, float]], color: Color) -> None:
        """A filled convex polygon with the given world vertices (either orientation)."""
        pixels = np.array([self.to_pixel(x, y) for x, y in points])
        rows, cols, cc, rr = self._window((pixels[:, 0].min(), pixels[:, 0].max()), (pixels[:, 1].min(), pixels[:, 1].max()))
        # Inside a convex polygon: on the same side of every edge.
        sides = []
        for (ac, ar), (bc, br) in zip(pixels, np.roll(pixels, -1, axis=0)):
            sides.append((bc - ac) * (rr - ar) - (br - ar) * (cc - ac))
        sides_array = np.array(np.broadcast_arrays(*sides))
        mask = np.all(sides_array >= 0, axis=0) | np.all(sides_array <= 0, axis=0)
        self._paint(rows, cols, mask, color)

    def grid(self, step: float, axes: bool = True) -> None:
        """Light grid lines every ``step`` world units, and the axes through the origin.

        In a view zoomed far out the step grows by powers of ten (at most ~20 lines per axis).
        """
        xmin, xmax, ymin, ymax = self.view
        span = max(xmax - xmin, ymax - ymin)
        while span / step > 20:
            step *= 10
        for value in np.arange(math.ceil(xmin / step) * step, xmax + 1e-9, step):
            self.line(value, ymin, value, ymax, 1, GRID)
        for value in np.arange(math.ceil(ymin / step) * step, ymax + 1e-9, step):
            self.line(xmin, value, xmax, value, 1, GRID)
        if axes:
            self.line(xmin, 0.0, xmax, 0.0, 2, AXIS)
            self.line(0.0, ymin, 0.0, ymax, 2, AXIS)

    def text(self, col: int, row: int, label: str, scale: int, color: Color) -> None:
        """``label`` in the bitmap font, top-left corner at pixel (col, row); unknown characters are blanks."""
        for i, char in enumerate(label):
            bitmap = _GLYPH_BITMAPS.get(char, _GLYPH_BITMAPS[" "])
            big = np.kron(bitmap, np.ones((scale, scale), dtype=bool))
            c0 = col + i * 4 * scale
            window = self.image[row : row + big.shape[0], c0 : c0 + big.shape[1]]
            window[big[: window.shape[0], : window.shape[1]]] = color


# -------------------------------------------------------------------- scenes
def _time_label(canvas: Canvas, t: float) -> None:
    canvas.text(10, 10, f"t = {t:.2f}", scale=max(2, canvas.size // 130), color=INK)


def _marker(canvas: Canvas, x: float, y: float, radius_px: float, color: Color) -> None:
    """A disc at (x, y); outside the view a ring at the view's edge instead."""
    cx, cy = canvas.clamp(x, y)
    if (cx, cy) == (x, y):
        canvas.disc(x, y, radius_px, color)
    else:
        canvas.ring(cx, cy, radius_px, 3, color)


def _draw_pendulum(canvas: Canvas, x: Sequence[float]) -> None:
    angle = x[0]
    # The angle is measured from the upright position: x1 = 0 points up, x1 = pi hangs down.
    tip = (math.sin(angle), math.cos(angle))
    canvas.ring(0.0, 0.0, canvas.scale_x * 1.0, 1, GRID)
    canvas.line(0.0, 0.0, 0.0, 1.0, 3, TARGET)  # the target: upright
    canvas.ring(0.0, 1.0, 10, 3, TARGET)
    canvas.line(0.0, 0.0, tip[0], tip[1], 8, STATE)
    canvas.disc(tip[0], tip[1], 14, STATE)
    canvas.disc(0.0, 0.0, 6, INK)


def _draw_car(canvas: Canvas, x: Sequence[float]) -> None:
    canvas.grid(1.0)
    target, target_heading = (4.0, 0.0), 0.75 * math.pi
    canvas.ring(*target, 12, 3, TARGET)
    canvas.line(*target, target[0] + 0.6 * math.cos(target_heading), target[1] + 0.6 * math.sin(target_heading), 3, TARGET)
    px, py = canvas.clamp(x[0], x[1], margin=0.2)
    heading = x[2]
    c, s = math.cos(heading), math.sin(heading)
    length, half_width = 0.8, 0.25
    # A triangle pointing along the heading, centred at the car's position.
    nose = (px + length * 0.6 * c, py + length * 0.6 * s)
    left = (px - length * 0.4 * c - half_width * s, py - length * 0.4 * s + half_width * c)
    right = (px - length * 0.4 * c + half_width * s, py - length * 0.4 * s - half_width * c)
    canvas.polygon((nose, left, right), STATE if (px, py) == (x[0], x[1]) else ACCENT)
    canvas.disc(px, py, 3, INK)


def _draw_phase(canvas: Canvas, x: Sequence[float], target: tuple[float, float] | None) -> None:
    canvas.grid(1.0)
    if target is not None:
        canvas.ring(*target, 12, 3, TARGET)
    _marker(canvas, x[0], x[1], 9, STATE)


def _draw_spring(canvas: Canvas, x: Sequence[float]) -> None:
    canvas.grid(1.0)
    canvas.ring(2.0, 2.0, 14, 3, TARGET)
    hand = canvas.clamp(x[0], x[1])
    mass = canvas.clamp(x[2], x[3])
    # The spring as a zig-zag of fixed count between hand and mass.
    dx, dy = mass[0] - hand[0], mass[1] - hand[1]
    length = math.hypot(dx, dy)
    if length > 1e-9:
        nx, ny = -dy / length, dx / length
        amplitude, coils = 0.08, 8
        points = [hand]
        for i in range(1, 2 * coils):
            fraction = i / (2 * coils)
            side = amplitude if i % 2 else -amplitude
            points.append((hand[0] + fraction * dx + side * nx, hand[1] + fraction * dy + side * ny))
        points.append(mass)
        canvas.polyline(points, 2, INK)
    half = 0.1  # the hand as a small square
    corners = [(hand[0] + sx * half, hand[1] + sy * half) for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
    canvas.polygon(corners, ACCENT)
    canvas.disc(*mass, 14, STATE)


def _draw_bar(canvas: Canvas, value: float) -> None:
    """One component as a bar from 0 along a horizontal axis."""
    canvas.grid(1.0, axes=False)
    canvas.line(canvas.view[0], 0.0, canvas.view[1], 0.0, 2, AXIS)
    end = canvas.clamp(value, 0.0)[0]
    canvas.polygon([(0.0, -0.3), (end, -0.3), (end, 0.3), (0.0, 0.3)], STATE)
    canvas.line(0.0, -0.5, 0.0, 0.5, 2, INK)


def _symmetric_view(extent: float, center: tuple[float, float] = (0.0, 0.0)) -> tuple[float, float, float, float]:
    return center[0] - extent, center[0] + extent, center[1] - extent, center[1] + extent


def _auto_extent(values: Sequence[float], minimum: float) -> float:
    """The smallest whole-number half-width >= minimum that shows every value (so the view zooms out, in steps)."""
    largest = max((abs(v) for v in values if math.isfinite(v)), default=0.0)
    return float(max(minimum, math.ceil(1.2 * largest)))


def render_state(problem: ControlAffineProblem, t: float, x: Any, size: int = 400) -> np.ndarray:
    """Draw the state ``x`` of ``problem`` at time ``t``.

    Parameters
    ----------
    problem:
        The problem; its ``render_kind`` picks the picture: ``"pendulum"`` (the arm at angle x1
        from upright), ``"car"`` (the Dubins car at (x1, x2) heading x3 and the target (4, 0)
        with heading 0.75 pi), ``"phase"`` (the phase plane (x1, x2) with the origin as target)
        or ``"spring"`` (the target problem: hand (x1, x2), mass (x3, x4), target (2, 2)). Any
        other kind shows the phase plane of the first two components, or a bar when n = 1.
    t:
        The time, printed in the top-left corner.
    x:
        The state, length n.
    size:
        Width and height of the image in pixels.

    Returns
    -------
    An array of shape ``(size, size, 3)`` and dtype uint8.
    """
    state = [float(v) for v in np.asarray(x, dtype=np.float64).reshape(-1)]
    if len(state) != problem.n:
        raise ValueError(f"x must have length n = {problem.n} for {problem.name}, got {len(state)}")
    kind = problem.render_kind
    if kind == "pendulum" and problem.n >= 2:
        canvas = Canvas(size, _symmetric_view(1.4))
        _draw_pendulum(canvas, state)
    elif kind == "car" and problem.n >= 3:
        canvas = Canvas(size, (-2.0, 6.0, -4.0, 4.0))
        _draw_car(canvas, state)
    elif kind == "spring" and problem.n >= 4:
        canvas = Canvas(size, (-1.5, 3.5, -1.5, 3.5))
        _draw_spring(canvas, state)
    elif problem.n >= 2:
        canvas = Canvas(size, _symmetric_view(_auto_extent(state[:2], 3.0)))
        _draw_phase(canvas, state, target=(0.0, 0.0) if kind == "phase" else None)
    else:
        canvas = Canvas(size, _symmetric_view(_auto_extent(state[:1], 2.0)))
        _draw_bar(canvas, state[0])
    _time_label(canvas, t)
    return canvas.image
