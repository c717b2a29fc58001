"""A run that loses its vehicle, or asks its wings for more than they can give.

The closed loop's guard stops a run whose position leaves its reference by more than the
scenario's ``position_error_limit`` (:func:`fwmav.closed_loop.dynamics.guard`). The
attitude reference is known only to the controllers where a position controller steers
the thrust (the flapping scenarios), so the attitude's limit is checked here, on the
recorded samples (:func:`attitude_lost`). :func:`largest_errors` is what a run's summary
line states; :func:`stroke_warning` what it adds when a flapping vehicle's stroke stays
beyond its mechanical limit (the motor-driven wings have no stop: a command they cannot
meet drives them past it; a motor that cannot hover within the limit is refused before the
run, :func:`fwmav.vehicle.flapping.motor_allocation.identify_motor`).
"""
import math

import numpy as np

ATTITUDE = ("e_roll", "e_pitch", "e_yaw")
POSITION = ("e_x", "e_y", "e_z")
#: Wingbeats beyond the stroke limit, in all, that make a warning.
WINGBEATS_BEYOND = 2.0


def error_norms(signals, names):
    """The norm of the errors ``names`` at each sample."""
    return np.sqrt(sum(np.asarray(signals[n], dtype=float) ** 2 for n in names))


def largest_errors(signals, where=None):
    """``(attitude, position)``: the largest norms of the attitude (rad) and position (m)
    errors over the recorded samples (those where ``where`` is True, if given; NaN if none
    is finite)."""
    out = []
    for names in (ATTITUDE, POSITION):
        norms = error_norms(signals, names)
        if where is not None:
            norms = norms[where]
        finite = norms[np.isfinite(norms)]
        out.append(float(finite.max()) if finite.size else math.nan)
    return tuple(out)


def attitude_lost(t, signals, limit):
    """``(time, error)`` of the first recorded sample whose attitude error norm exceeds
    ``limit`` (rad), or None."""
    if not limit < math.inf:
        return None
    norms = error_norms(signals, ATTITUDE)
    beyond = np.flatnonzero(norms > limit)
    if beyond.size == 0:
        return None
    return float(t[beyond[0]]), float(norms[beyond[0]])


def stroke_warning(t, signals, flapping):
    """A sentence if the recorded stroke of either wing stayed at or beyond the vehicle's
    ``stroke_limit`` for more than :data:`WINGBEATS_BEYOND` wingbeats in all, else None (the
    prescribed wings' samples fall on their stroke reversals, where a clipped command puts
    the stroke at the limit).
    ``flapping``: the vehicle's ``[vehicle.flapping]`` table (None: no wings)."""
    if flapping is None or "stroke_left" not in signals or len(t) < 2:
        return None
    limit = float(flapping.stroke_limit)
    step = float(np.median(np.diff(t)))
    worst = 0.0
    for name in ("stroke_left", "stroke_right"):
        stroke = _stroke_reach(signals, name, 2 * math.pi * flapping.wingbeat_frequency)
        worst = max(worst, float(np.nanmax(stroke, initial=0.0)))
        # at the limit counts: the prescribed wings' allocation clips a command there
        beyond = np.count_nonzero(stroke >= limit * (1 - 1e-9)) * step
        if beyond * flapping.wingbeat_frequency > WINGBEATS_BEYOND:
            return (f"warning: the {name.split('_')[1]} wing's stroke was at or beyond its "
                    f"{math.degrees(limit):.1f} deg limit for {beyond:.3g} s (reaching "
                    f"{math.degrees(worst):.0f} deg): the wings cannot give what the "
                    f"controllers command")
    return None


def _stroke_reach(signals, name, omega):
    """How far the stroke of wing ``name`` reaches at each sample: ``|φ|``, or where the
    wings' stroke is a state of the plant (the motor's ``plant.wings``: φ, φ̇, ψ, ψ̇ per wing)
    ``sqrt(φ² + (φ̇/ω)²)``, the peak of the sinusoid through that state -- which a sample taken
    once a wingbeat, at one phase, would not see."""
    first = 0 if name.endswith("left") else 4
    angle, rate = f"plant.wings[{first}]", f"plant.wings[{first + 1}]"
    if angle in signals and rate in signals:
        phi = np.asarray(signals[angle], dtype=float)
        return np.sqrt(phi ** 2 + (np.asarray(signals[rate], dtype=float) / omega) ** 2)
    return np.abs(np.asarray(signals[name], dtype=float))
