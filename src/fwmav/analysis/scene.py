"""A 3-D view of the vehicle: its body at a pose, its axes, its wings, the reference and the
flown path, drawn into an RGB image. Shared by ``fwmav animate`` (:mod:`.animation`) and the
environments' ``render_mode="rgb_array"`` (:mod:`fwmav.envs`).

The view is a fixed orthographic camera (azimuth :data:`AZIMUTH`, elevation
:data:`ELEVATION`) projected by hand and drawn with matplotlib's Agg canvas as flat
polygons in painter's order: no OpenGL, no screen, the same pixels on every machine. It is
drawn with the inertial z axis (down, (61)) pointing down the image: what is drawn is the
frame ``(x, −y, −z)``, x forward, y left, z up.

What is drawn:

- the torso as a box of the vehicle's size (:func:`geometry`), its body axes x, y, z in
  red, green and blue;
- on a vehicle with wings, both wings as their planforms (a half ellipse of the wing's
  length and mean chord, its leading edge straight) at the stroke φ and rotation ψ of
  :mod:`fwmav.vehicle.flapping.frames`, hinged where the vehicle's hinges are;
- the reference path dashed, the flown path solid, a grid on the ground below both.
"""
from __future__ import annotations

import math

import numpy as np

AZIMUTH = math.radians(-55.0)
ELEVATION = math.radians(22.0)
#: Points along a wing's span of its drawn planform.
_SPAN_POINTS = 12
_FLIP = np.array([1.0, -1.0, -1.0])       # fwmav's frames (z down) to the drawn one (z up)
_BOX_FACES = ((0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4),
              (1, 3, 7, 5))


def geometry(vehicle) -> dict:
    """What the view needs of a vehicle, as plain data (``run.json`` records it):
    ``body`` the torso's half sizes along body x, y, z (m), from its radius of gyration;
    ``wing`` its length, mean chord and the right hinge in body axes, or None; and the
    ``wingbeat_frequency`` (Hz) where the vehicle flaps."""
    inertia = np.diag(np.asarray(vehicle.inertia, dtype=float))
    gyration = float(np.sqrt(max(inertia.max(), 0.0) / vehicle.mass))
    body = [0.6 * gyration, 0.35 * gyration, 1.0 * gyration]
    flapping = getattr(vehicle, "flapping", None)
    wing, frequency = None, None
    if flapping is not None:
        w = flapping.wing
        wing = {"length": w.length, "mean_chord": w.mean_chord, "hinge": list(w.hinge)}
        frequency = flapping.wingbeat_frequency
    elif vehicle.wing.get("length") and vehicle.wing.get("mean_chord"):
        length = vehicle.wing["length"]     # the averaged vehicle: wings at rest, hinged on top
        wing = {"length": length, "mean_chord": vehicle.wing["mean_chord"],
                "hinge": [0.0, 0.2 * length, -body[2]]}
        frequency = vehicle.wing.get("wingbeat_frequency")
    return {"body": body, "wing": wing, "wingbeat_frequency": frequency}


def reach(geometry: dict) -> float:
    """How far the vehicle's drawing reaches from its origin, m."""
    body = float(np.linalg.norm(geometry["body"]))
    wing = geometry.get("wing")
    if wing:
        body = max(body, float(np.linalg.norm(wing["hinge"])) + wing["length"])
    return body


def rotation_inertial_from_body(attitude) -> np.ndarray:
    """``R_IB`` of eq. (2) at the Euler angles (roll, pitch, yaw)."""
    from fwmav.vehicle.kinematics import rotation_inertial_from_body as r_ib
    return r_ib(np.asarray(attitude, dtype=float))


def wing_outline(geometry: dict, side: float, stroke: float, rotation: float) -> np.ndarray:
    """The planform of the wing on ``side`` (−1 left, +1 right) in body axes, shape (k, 3):
    leading edge from hinge to tip, then the trailing edge back (:mod:`..frames` axes)."""
    from fwmav.vehicle.flapping.frames import wing_axes
    wing = geometry["wing"]
    span, _, chord, _ = (np.array(a) for a in wing_axes(side, stroke, rotation))
    hinge = np.array(wing["hinge"], dtype=float) * np.array([1.0, side, 1.0])
    r = np.linspace(0.0, 1.0, _SPAN_POINTS)
    # a half ellipse of area R c̄: c(r) = (4 c̄ / π) sqrt(1 − (r/R)²), a little rounded at the root
    width = 4.0 * wing["mean_chord"] / math.pi * np.sqrt(np.clip(1.0 - r ** 2, 0.0, 1.0))
    lead = hinge + np.outer(r * wing["length"], span)
    trail = lead + np.outer(width, chord)
    return np.vstack((lead, trail[::-1]))


class Scene:
    """A fixed camera on a region of space, and the artists it redraws at each frame.

    Parameters
    ----------
    geometry : dict
        From :func:`geometry`.
    low, high : array_like, shape (3,)
        Corners (inertial frame, m) of what must stay in view, e.g. the reference and the
        flown path; the vehicle's :func:`reach` is added around them.
    size : (int, int)
        Width and height of the image, pixels.
    """

    def __init__(self, geometry: dict, low, high, size=(800, 600)):
        # matplotlib is imported here: run.json records geometry() of every run, with or
        # without figures, and `fwmav simulate --no-figures` does not load it
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
        from matplotlib.patches import Polygon
        self.geometry = geometry
        self.size = (int(size[0]), int(size[1]))
        ca, sa = math.cos(AZIMUTH), math.sin(AZIMUTH)
        ce, se = math.cos(ELEVATION), math.sin(ELEVATION)
        self._right = np.array([-sa, ca, 0.0])
        self._up = np.array([-se * ca, -se * sa, ce])
        self._ahead = -np.array([ce * ca, ce * sa, se])      # into the picture
        margin = 1.15 * reach(geometry)
        low, high = np.minimum(low, high), np.maximum(low, high)
        corners = np.array([[a, b, c] for a in (low[0] - margin, high[0] + margin)
                            for b in (low[1] - margin, high[1] + margin)
                            for c in (low[2] - margin, high[2] + margin)])
        self._ground = float(np.max(corners[:, 2]))     # the lowest point (z down)
        dpi = 100
        self.figure = Figure(figsize=(self.size[0] / dpi, self.size[1] / dpi), dpi=dpi)
        self.canvas = FigureCanvasAgg(self.figure)
        axes = self.figure.add_axes((0.0, 0.0, 1.0, 1.0))
        axes.set_axis_off()
        self.axes = axes
        flat = self._project(corners)
        centre = 0.5 * (flat.min(axis=0) + flat.max(axis=0))
        half = 0.5 * (flat.max(axis=0) - flat.min(axis=0)) * 1.05
        aspect = self.size[1] / self.size[0]
        half = np.array([max(half[0], half[1] / aspect), max(half[1], half[0] * aspect)])
        axes.set_xlim(centre[0] - half[0], centre[0] + half[0])
        axes.set_ylim(centre[1] - half[1], centre[1] + half[1])
        self._draw_ground(corners)
        self.reference, = axes.plot([], [], color="0.45", ls="--", lw=1.0, zorder=1)
        self.flown, = axes.plot([], [], color="tab:blue", lw=1.2, zorder=2)
        self.faces = [axes.add_patch(Polygon(np.zeros((4, 2)), closed=True, fc="0.55",
                                             ec="0.2", lw=0.6)) for _ in _BOX_FACES]
        self.wings = []
        if geometry.get("wing"):
            self.wings = [axes.add_patch(Polygon(np.zeros((3, 2)), closed=True,
                                                 fc=(0.95, 0.75, 0.3, 0.55), ec="0.3",
                                                 lw=0.7)) for _ in (-1, 1)]
        self.body_axes = [axes.plot([], [], color=c, lw=2.0)[0]
                          for c in ("tab:red", "tab:green", "tab:blue")]
        self.text = axes.text(0.01, 0.99, "", transform=axes.transAxes, va="top", ha="left",
                              family="monospace", fontsize=10, zorder=100)

    def _project(self, points) -> np.ndarray:
        drawn = np.atleast_2d(points) * _FLIP
        return np.column_stack((drawn @ self._right, drawn @ self._up))

    def _depth(self, points) -> float:
        return float(np.mean((np.atleast_2d(points) * _FLIP) @ self._ahead))

    def _draw_ground(self, corners) -> None:
        low, high = corners.min(axis=0), corners.max(axis=0)
        for k in range(2):
            for value in np.linspace(low[k], high[k], 9):
                a, b = low.copy(), high.copy()
                a[k] = b[k] = value
                a[2] = b[2] = self._ground
                line = self._project(np.array([a, b]))
                self.axes.plot(line[:, 0], line[:, 1], color="0.85", lw=0.7, zorder=0)

    def draw(self, attitude, position, wings=None, flown=None, reference=None,
             text: str = "") -> np.ndarray:
        """The image of the vehicle at a pose, shape ``(height, width, 3)``, uint8.

        Parameters
        ----------
        attitude, position : array_like, shape (3,)
            ``q_r`` (rad) and ``q_t`` (m, inertial frame).
        wings : array_like, shape (4,), optional
            ``(stroke_left, stroke_right, rotation_left, rotation_right)`` (rad); the wings
            at rest if not given.
        flown, reference : array_like, shape (k, 3), optional
            Paths to draw (inertial frame, m).
        text : str
            Lines printed in the top left corner.
        """
        rotation = rotation_inertial_from_body(attitude)
        position = np.asarray(position, dtype=float)
        place = lambda body: position + np.atleast_2d(body) @ rotation.T   # noqa: E731
        hx, hy, hz = self.geometry["body"]
        box = np.array([[sx * hx, sy * hy, sz * hz] for sx in (-1, 1) for sy in (-1, 1)
                        for sz in (-1, 1)])
        corners = place(box)
        pieces = []
        for patch, face in zip(self.faces, _BOX_FACES):
            points = corners[list(face)]
            patch.set_xy(self._project(points))
            pieces.append((patch, self._depth(points)))
        angles = np.zeros(4) if wings is None else np.asarray(wings, dtype=float)
        for patch, side, k in zip(self.wings, (-1.0, 1.0), (0, 1)):
            outline = place(wing_outline(self.geometry, side, angles[k], angles[2 + k]))
            patch.set_xy(self._project(outline))
            pieces.append((patch, self._depth(outline)))
        for order, (patch, _) in enumerate(sorted(pieces, key=lambda p: -p[1])):
            patch.set_zorder(10 + order)
        length = 1.6 * max(self.geometry["body"])
        origin = self._project(position)[0]
        for k, line in enumerate(self.body_axes):
            tip = self._project(place(length * np.eye(3)[k]))[0]
            line.set_data([origin[0], tip[0]], [origin[1], tip[1]])
            line.set_zorder(60)
        for line, path in ((self.flown, flown), (self.reference, reference)):
            if path is not None and len(path):
                flat = self._project(np.asarray(path, dtype=float))
                line.set_data(flat[:, 0], flat[:, 1])
            else:
                line.set_data([], [])
        self.text.set_text(text)
        self.canvas.draw()
        return np.asarray(self.canvas.buffer_rgba())[:, :, :3].copy()
