"""The reference envelope (78) on which the stability conditions are evaluated.

The attitude reference of a scenario, sampled over its horizon: the states
``x_r1 = x_r1d(t)``, ``x_r2 = ẋ_r1d(t)`` at which :mod:`fwmav.analysis.stability` takes
the worst case of each condition of Sec. IV.
"""
import math
from dataclasses import dataclass

import numpy as np

from ..references import sinusoid_samples
from .stability_report import EnvelopeState

MIN_SAMPLES = 2001
SAMPLES_PER_PERIOD = 200


@dataclass(frozen=True)
class Envelope:
    """Reference (78): times (N,), angles, rates, accelerations (N, 3)."""
    t: np.ndarray
    angles: np.ndarray
    rates: np.ndarray
    accelerations: np.ndarray

    def state(self, i):
        return EnvelopeState(float(self.t[i]), tuple(map(float, self.angles[i])),
                             tuple(map(float, self.rates[i])))


def sample_count(scenario):
    """Number of envelope samples: ≥ MIN_SAMPLES and ≥ SAMPLES_PER_PERIOD per fastest period."""
    periods = scenario.duration * np.abs(scenario.reference[1, :3]).max() / (2 * np.pi)
    return max(MIN_SAMPLES, int(math.ceil(periods * SAMPLES_PER_PERIOD)) + 1)


def reference_envelope(scenario, samples=None, times=None):
    """Sample the attitude reference of ``scenario`` (``fwmav.references.sinusoid``)."""
    if times is None:
        times = np.linspace(0.0, scenario.duration, samples or sample_count(scenario))
    t = np.atleast_1d(np.asarray(times, dtype=float))
    q, dq, ddq = sinusoid_samples(t, np.ascontiguousarray(scenario.reference[:, :3],
                                                            dtype=float))
    return Envelope(t, q, dq, ddq)
