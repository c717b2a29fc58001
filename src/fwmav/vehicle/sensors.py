"""The sensors of a sampled-data loop: what the controllers measure of the plant state.

At each sample instant the loop takes the true plant state of ``delay`` seconds before
(a whole number of sample periods; the state at t = 0 until then) and hands it to the
sensor model with 12 seeded standard normal draws (:mod:`fwmav.closed_loop.sampled`).
The scenario's ``[sensors]`` are the built-in ``white-noise``: the (delayed) state plus
white noise of the standard deviations the table gives, per measured quantity (angles,
rates, position, velocity). The paper's simulations measure the state exactly; so do
scenarios without a sample rate, which run no sensor at all.

With ``filter_frequency`` the state first passes a second-order Butterworth low-pass
filter, integrated with the plant between samples (an anti-aliasing filter before the
sampler),

    ÿ_f = ω_c² (x − y_f) − √2 ω_c ẏ_f,        ω_c = 2π filter_frequency,

and the sample reads ``y_f``. A flapping-wing vehicle needs it: sampled once per
wingbeat, always at the same phase, its unfiltered rates carry the wingbeat's
oscillation as a constant offset (docs/flapping-results.md).
"""
import numpy as np

from ..components import Param, Sensor, State, compiled
from ..schema.realism import Sensors as SensorsTable


@compiled
def white_noise(t, x, noise, y, filtered, filtered_speed, std, cutoff):
    """``y = x + σ ⊙ n``: the (delayed, or filtered) state plus white noise of deviations σ."""
    source = filtered if filtered.size > 0 else x
    for i in range(12):
        y[i] = source[i] + std[i] * noise[i]


@compiled
def low_pass(t, x, trig, filtered, filtered_rate, filtered_speed, filtered_speed_rate, std,
             cutoff):
    """The second-order Butterworth filter of each measured quantity (none: no states)."""
    w = cutoff[0]
    for i in range(filtered.size):
        filtered_rate[i] = filtered_speed[i]
        filtered_speed_rate[i] = (w * w * (x[i] - filtered[i])
                                  - np.sqrt(2.0) * w * filtered_speed[i])


class WhiteNoise(Sensor):
    """The scenario's ``[sensors]``: white noise on each measured quantity, a delay, and an
    optional anti-aliasing filter."""
    name = "white-noise"
    Table = SensorsTable
    states = {"filtered": State("filtered", "the filtered plant state", "rad, rad/s, m, m/s"),
              "filtered_speed": State("filtered", "its rate")}
    parameters = {"std": Param(12, "standard deviations of the measured angles, rates, "
                                   "position and velocity", "rad, rad/s, m, m/s"),
                  "cutoff": Param(1, "ω_c of the filter; 0: none", "rad/s")}
    update = white_noise
    track = low_pass

    @classmethod
    def dims(cls, table, context):
        return {"filtered": 12 if table.filter_frequency > 0 else 0}

    @classmethod
    def values(cls, table, context):
        from ..scenarios.realism import sensors_from
        return {"std": sensors_from(table).noise_std,
                "cutoff": [2.0 * np.pi * table.filter_frequency]}

    @classmethod
    def initial(cls, table, context, values):
        return {"filtered": context.y0} if table.filter_frequency > 0 else {}
