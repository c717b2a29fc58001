"""The sensors are a component: the scenario's [sensors] a built-in, a user's in its place."""
import numpy as np
import pytest

from fwmav import simulate
from fwmav.config import read_toml
from fwmav.errors import ConfigError
from fwmav.scenarios.model import DATA_DIR, load_scenario, scenario_from_dict

BIASED = '''
from pydantic import Field

from fwmav.components import Param, Sensor, compiled
from fwmav.schema import Table


class BiasTable(Table):
    roll_bias: float = Field(0.0, description="rad, offset of the measured roll")


@compiled
def biased(t, x, noise, y, roll_bias):
    for i in range(12):
        y[i] = x[i]
    y[0] += roll_bias


class RollBias(Sensor):
    Table = BiasTable
    parameters = {"roll_bias": Param((), "offset of the measured roll", "rad")}
    update = biased
'''


def _with_sensors(tmp_path, table):
    data = read_toml(DATA_DIR / "realistic-pd.toml")
    data["sensors"] = table
    return scenario_from_dict(data, source=str(tmp_path / "realistic-pd-sensors.toml"))


def test_a_user_sensor_equal_to_the_built_in_computes_the_same(tmp_path):
    (tmp_path / "mine.py").write_text(
        "from fwmav.vehicle.sensors import WhiteNoise\n\n\n"
        "class Mine(WhiteNoise):\n    name = 'mine'\n")
    user = simulate(load_scenario("realistic-pd", {"sensors.model":
                                                   f"{tmp_path / 'mine.py'}:Mine"}),
                    duration=0.5)
    built_in = simulate("realistic-pd", duration=0.5)
    for k in built_in.signals:
        np.testing.assert_array_equal(user.signals[k], built_in.signals[k], err_msg=k)


def test_a_biased_roll_sensor_offsets_the_true_roll_by_the_bias(tmp_path):
    (tmp_path / "biased.py").write_text(BIASED)
    ref = f"{tmp_path / 'biased.py'}:RollBias"
    runs = {b: simulate(_with_sensors(tmp_path, {"model": ref, "roll_bias": b}), duration=4.0)
            for b in (0.0, 0.02)}
    assert all(r.status == 0 for r in runs.values())
    late = runs[0.0].t > 2.0
    # the controller holds the measured roll on the reference: the true one sits a bias below
    shift = np.mean(runs[0.02]["e_roll"][late] - runs[0.0]["e_roll"][late])
    assert shift == pytest.approx(-0.02, rel=0.1)
    assert abs(np.mean(runs[0.02]["e_pitch"][late] - runs[0.0]["e_pitch"][late])) < 2e-3


def test_a_sensor_model_needs_a_sampled_loop_and_a_track_law_for_its_states(tmp_path):
    (tmp_path / "biased.py").write_text(BIASED)
    with pytest.raises(ConfigError, match="sample_rate"):
        load_scenario("paper-pd", {"sensors.model": f"{tmp_path / 'biased.py'}:RollBias"})
    (tmp_path / "stateful.py").write_text(BIASED.replace(
        "    update = biased", "    states = {'drift': State(3)}\n    update = biased").replace(
        "import Param, Sensor", "import Param, Sensor, State").replace(
        "def biased(t, x, noise, y, roll_bias)", "def biased(t, x, noise, y, roll_bias, drift)"))
    with pytest.raises(ConfigError, match="no compiled track"):
        load_scenario("realistic-pd", {"sensors.model": f"{tmp_path / 'stateful.py'}:RollBias"})


def test_an_averaging_sensor_integrates_with_the_plant_and_dumps_at_each_sample():
    from fwmav.simulation import build_run
    from fwmav.vehicle.model import load_vehicle
    vehicle = load_vehicle("hummingbird-robot")
    plain = build_run(load_scenario("realistic-pd"), vehicle)
    assert not any(n.startswith("sensor.") for n in plain.state_names)
    sc = load_scenario("realistic-pd", {"sensors.average": True, "sensors.delay": 0.0})
    run = build_run(sc, vehicle)
    at = run.states("sensor.integral[")
    assert at.stop - at.start == 12
    np.testing.assert_allclose(run.x0[at], run.x0[:12] * 1e-3)      # a period at x(0)
    averaged = simulate(sc, duration=2.0)
    exact = simulate(load_scenario("realistic-pd", {"sensors.delay": 0.0}), duration=2.0)
    assert averaged.status == exact.status == 0
    for i in range(12):      # recorded after each sample has read and reset the integral
        assert np.all(averaged[f"sensor.integral[{i}]"] == 0.0)
    late = averaged.t > 1.0
    rms = {name: np.sqrt(np.mean(r["e_roll"][late] ** 2)) for name, r in
           (("averaged", averaged), ("exact", exact))}
    assert rms["averaged"] != rms["exact"] and rms["averaged"] < 2 * rms["exact"]
    with pytest.raises(ConfigError, match="average and a delay"):
        load_scenario("realistic-pd", {"sensors.average": True})
