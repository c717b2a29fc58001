"""The sensors of a sampled-data loop: what the controllers measure of the plant state.

At each sample instant the loop takes the true plant state of ``delay`` seconds before
(a whole number of sample periods; the state at t = 0 until then) and hands it to the
sensor model with 12 seeded standard normal draws (:mod:`fwmav.closed_loop.sampled`).
The scenario's ``[sensors]`` are the built-in ``white-noise``: the (delayed) state plus
white noise of the standard deviations the table gives, per measured quantity (angles,
rates, position, velocity). The paper's simulations measure the state exactly; so do
scenarios without a sample rate, which run no sensor at all.

With ``average = true`` each sample reads instead the mean of the state over the sample
period before it, an integrate-and-dump sampler: the sensor integrates the state with
the plant, ``İ = x``, and at the sample reads ``I / T`` and resets ``I`` to zero. In a
loop that samples once per wingbeat it measures the wingbeat mean, which a flapping
vehicle's controller needs: sampled at the same phase of every wingbeat, the
instantaneous state carries the wingbeat's oscillation as a constant offset
(docs/flapping-results.md).
"""
from ..components import Param, Sensor, State, compiled
from ..errors import ConfigError
from ..schema.realism import Sensors as SensorsTable


@compiled
def white_noise(t, x, noise, y, integral, std, period):
    """``y = x + σ ⊙ n``: the (delayed) state, or its mean over the last period, plus white
    noise of standard deviations σ; the integral is then reset."""
    if integral.size > 0:
        for i in range(12):
            y[i] = integral[i] / period[0] + std[i] * noise[i]
            integral[i] = 0.0
    else:
        for i in range(12):
            y[i] = x[i] + std[i] * noise[i]


@compiled
def integrate(t, x, trig, integral, integral_rate, std, period):
    """``İ = x`` between samples (no states without ``average``)."""
    for i in range(integral.size):
        integral_rate[i] = x[i]


class WhiteNoise(Sensor):
    """The scenario's ``[sensors]``: white noise on each measured quantity, a delay, or the
    mean over the sample period."""
    name = "white-noise"
    Table = SensorsTable
    states = {"integral": State("averaged", "integral of the plant state since the last "
                                            "sample", "rad s, rad, m s, m")}
    parameters = {"std": Param(12, "standard deviations of the measured angles, rates, "
                                   "position and velocity", "rad, rad/s, m, m/s"),
                  "period": Param(1, "the sample period T", "s")}
    update = white_noise
    track = integrate

    @classmethod
    def dims(cls, table, context):
        return {"averaged": 12 if table.average else 0}

    @classmethod
    def values(cls, table, context):
        from ..scenarios.realism import sensors_from
        rate = context.scenario.sample_rate
        if table.average and rate is None:
            raise ConfigError("[sensors] average needs [control] sample_rate")
        return {"std": sensors_from(table).noise_std,
                "period": [1.0 / rate if rate else 0.0]}

    @classmethod
    def initial(cls, table, context, values):
        # the first sample (t = 0) reads the initial state: as if it had held it a period
        return {"integral": context.y0 * values["period"][0]} if table.average else {}
