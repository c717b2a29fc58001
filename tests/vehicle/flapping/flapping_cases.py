"""Shared by the tests of tests/vehicle/flapping (imported as ``from flapping_cases import``):
the flapping vehicle, a test wing whose chord is a known polynomial, and wingbeat means."""
import numpy as np
from fwmav.vehicle.flapping.reference import wing_moments
from fwmav.vehicle.flapping.wrench import body_wrench
from fwmav.vehicle.model import load_vehicle

VEHICLE = load_vehicle("flapping-hummingbird")
TABLE = VEHICLE.flapping
R = TABLE.wing.length


def chord(r):
    """A tapered wing of about the hummingbird's size, root and tip chords 12 and 14 mm."""
    x = r / R
    return 0.012 + 0.03 * x - 0.028 * x ** 2


def polynomial_wing(**options):
    """``[vehicle.flapping]`` of the hummingbird with the moments of :func:`chord`."""
    moments = wing_moments(chord, R)
    return TABLE.model_copy(update={"wing": TABLE.wing.model_copy(update=moments), **options})


def cycle_average(cycle, geometry, nu=(0.0, 0.0, 0.0), omega=(0.0, 0.0, 0.0), points=4000):
    """The mean over the wingbeat of ``body_wrench`` at a constant body velocity and rate, by
    the midpoint rule (independent of the tethered quadrature)."""
    nu, omega = np.asarray(nu, float), np.asarray(omega, float)
    f = cycle[1]
    out = np.zeros(6)
    total = np.zeros(6)
    for k in range(points):
        total += body_wrench(cycle[0] + (k + 0.5) / (points * f), cycle, nu, omega, geometry,
                             out)
    return total / points
