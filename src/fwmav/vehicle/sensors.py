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
(docs/flapping-results.md). With ``average_periods = N`` the mean is over the last ``N``
sample periods, a sliding window: the integrals of the ``N − 1`` periods before the last are
held as states (``past``, no rate), shifted at each sample. In a loop that samples ``N`` times
a wingbeat it still measures the wingbeat mean, at every sample.
"""
import numpy as np

from ..components import Param, Sensor, State, compiled
from ..errors import ConfigError
from ..schema.realism import Sensors as SensorsTable


@compiled
def white_noise(t, x, noise, y, integral, past, std, period):
    """``y = x + σ ⊙ n``: the (delayed) state, or its mean over the last ``N`` periods
    (``past`` holds the integrals of the ``N − 1`` before the last), plus white noise of
    standard deviations σ; the integral is then shifted into ``past`` and reset."""
    if integral.size > 0:
        held = past.size // 12
        for i in range(12):
            total = integral[i]
            for k in range(held):
                total += past[12 * k + i]
            y[i] = total / ((held + 1) * period[0]) + std[i] * noise[i]
            for k in range(held - 1, 0, -1):
                past[12 * k + i] = past[12 * (k - 1) + i]
            if held > 0:
                past[i] = integral[i]
            integral[i] = 0.0
    else:
        for i in range(12):
            y[i] = x[i] + std[i] * noise[i]


@compiled
def integrate(t, x, trig, integral, past, integral_rate, past_rate, std, period):
    """``İ = x`` between samples, the held integrals constant (no states without
    ``average``)."""
    for i in range(integral.size):
        integral_rate[i] = x[i]
    for i in range(past.size):
        past_rate[i] = 0.0


class WhiteNoise(Sensor):
    """The scenario's ``[sensors]``: white noise on each measured quantity, a delay, or the
    mean over the sample period."""
    name = "white-noise"
    Table = SensorsTable
    states = {"integral": State("averaged", "integral of the plant state since the last "
                                            "sample", "rad s, rad, m s, m"),
              "past": State("held", "integrals of the N - 1 sample periods before the last, "
                                    "the latest first", "rad s, rad, m s, m")}
    parameters = {"std": Param(12, "standard deviations of the measured angles, rates, "
                                   "position and velocity", "rad, rad/s, m, m/s"),
                  "period": Param(1, "the sample period T", "s")}
    update = white_noise
    track = integrate

    @classmethod
    def dims(cls, table, context):
        return {"averaged": 12 if table.average else 0,
                "held": 12 * (table.average_periods - 1) if table.average else 0}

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
        # the first sample (t = 0) reads the initial state: as if it had held it N periods
        if not table.average:
            return {}
        period = context.y0 * values["period"][0]
        return {"integral": period, "past": np.tile(period, table.average_periods - 1)}
