"""What an environment's ``render()`` draws: the scene of ``fwmav animate``
(:mod:`fwmav.analysis.scene`) at the true state, with the path of the episode so far and
the reference.

The camera is fixed on a box around the reference and the path, at least
:data:`MIN_HALF_SIZE` across each way; when the vehicle leaves it, the box grows to hold
the whole path again and the camera moves back. On the flapping plants a step is a
wingbeat and the state is the one at stroke reversal: the body is drawn where it is at
each reversal, the wings at rest (their angles within a wingbeat are not part of the
environment's state).
"""
import numpy as np

from ..analysis.animation import PATH_POINTS
from ..analysis.scene import Scene, geometry

#: Half the side of the smallest box the camera shows, m.
MIN_HALF_SIZE = 0.05
SIZE = (480, 360)
_ATTITUDE, _POSITION = slice(0, 3), slice(6, 9)
_REFERENCE = slice(21, 24)      # the position references in the observation


class View:
    """The scene of one environment, and the paths of its current episode."""

    def __init__(self, vehicle, period):
        self.shape = geometry(vehicle)
        self.period = period
        self.scene, self.box = None, None
        self.reset()

    def reset(self):
        self.flown, self.reference = [], []

    def record(self, state, obs):
        self.flown.append(np.array(state[_POSITION], dtype=float))
        self.reference.append(np.array(obs[_REFERENCE], dtype=float))

    def frame(self, state, obs, t):
        points = np.vstack(self.flown + self.reference)
        points = points[np.all(np.isfinite(points), axis=1)]
        if points.size == 0:
            points = np.zeros((1, 3))
        if (self.scene is None or np.any(points.min(axis=0) < self.box[0])
                or np.any(points.max(axis=0) > self.box[1])):
            centre = 0.5 * (points.min(axis=0) + points.max(axis=0))
            half = np.maximum(0.5 * (points.max(axis=0) - points.min(axis=0)) * 1.5,
                              MIN_HALF_SIZE)
            self.box = (centre - half, centre + half)
            self.scene = Scene(self.shape, *self.box, size=SIZE)
        error_r = np.linalg.norm(obs[12:15] - state[_ATTITUDE])
        error_t = np.linalg.norm(obs[_REFERENCE] - state[_POSITION])
        text = (f"t = {t:8.4f} s\n|e_r1| = {1e3 * error_r:8.3f} mrad\n"
                f"|e_t1| = {1e3 * error_t:8.3f} mm")
        every = max(1, len(self.flown) // PATH_POINTS)          # a path of a few hundred
        flown = np.array(self.flown[::every] + self.flown[-1:])   # points, ending here
        return self.scene.draw(state[_ATTITUDE], state[_POSITION], flown=flown,
                               reference=np.array(self.reference[::every]), text=text)
