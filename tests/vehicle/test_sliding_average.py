"""The averaging sensors over the last N sample periods: a sliding window of the state's mean."""
import numpy as np
import pytest

from fwmav import simulate
from fwmav.errors import ConfigError
from fwmav.scenarios.model import load_scenario
from fwmav.vehicle.sensors import white_noise


@pytest.mark.parametrize("n", [1, 2, 4])
def test_each_sample_reads_the_mean_of_the_last_n_periods(n):
    period = 0.01
    rng = np.random.default_rng(0)
    means = rng.normal(size=(12, 12))               # the state's mean over each period
    integral = means[0] * period
    past = np.tile(integral, n - 1)                 # as if the first had held n periods
    read = []
    for k in range(1, 12):
        y = np.empty(12)
        white_noise(0.0, np.zeros(12), np.zeros(12), y, integral, past, np.zeros(12),
                    np.array([period]))
        read.append(y)
        integral[:] = means[k] * period             # the next period, integrated
    for k, y in enumerate(read):
        window = [means[max(j, 0)] for j in range(k - n + 1, k + 1)]
        np.testing.assert_allclose(y, np.mean(window, axis=0), rtol=1e-12, atol=1e-14)


def test_a_window_needs_the_averaging_sensor_and_is_bounded():
    with pytest.raises(ConfigError, match="average_periods needs average = true"):
        load_scenario("realistic-pd", {"sensors.average_periods": 4})
    with pytest.raises(ConfigError, match="average_periods"):
        load_scenario("flapping-hover", {"sensors.average_periods": 65})


def test_four_samples_a_wingbeat_with_the_wingbeat_mean_hold_hover_on_the_beating_wings():
    # sampled four times a wingbeat, the command held for the wingbeat, the sensors reading
    # the mean over the last wingbeat at every sample
    fast = simulate(load_scenario("flapping-hover", {"control.sample_rate": 136.0,
                                                     "sensors.average_periods": 4}))
    assert fast.succeeded
    settled = fast.t >= 5
    rms = {a: np.sqrt(np.mean(np.asarray(fast[f"e_{a}"])[settled] ** 2)) for a in "xyz"}
    # (once a wingbeat: 1.5, 0.9, 0.4 mm; four times with the mean of a quarter: z 3.1 mm)
    assert rms["x"] < 2e-3 and rms["y"] < 2e-3 and rms["z"] < 1e-3, rms
