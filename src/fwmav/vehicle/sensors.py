"""The sensors of a sampled-data loop: what the controllers measure of the plant state.

At each sample instant the loop takes the true plant state of ``delay`` seconds before
(a whole number of sample periods; the state at t = 0 until then) and hands it to the
sensor model with 12 seeded standard normal draws (:mod:`fwmav.closed_loop.sampled`).
The scenario's ``[sensors]`` are the built-in ``white-noise``: the delayed state plus
white noise of the standard deviations the table gives, per measured quantity (angles,
rates, position, velocity). The paper's simulations measure the state exactly; so do
scenarios without a sample rate, which run no sensor at all.
"""
from ..components import Param, Sensor, compiled
from ..schema.realism import Sensors as SensorsTable


@compiled
def white_noise(t, x, noise, y, std):
    """``y = x + σ ⊙ n``: the (delayed) state plus white noise of standard deviations σ."""
    for i in range(12):
        y[i] = x[i] + std[i] * noise[i]


class WhiteNoise(Sensor):
    """The scenario's ``[sensors]``: white noise on each measured quantity, and a delay."""
    name = "white-noise"
    Table = SensorsTable
    parameters = {"std": Param(12, "standard deviations of the measured angles, rates, "
                                   "position and velocity", "rad, rad/s, m, m/s")}
    update = white_noise

    @classmethod
    def values(cls, table, context):
        from ..scenarios.realism import sensors_from
        return {"std": sensors_from(table).noise_std}
