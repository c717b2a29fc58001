"""A misspelt key or table is refused, naming the file, the table, the key and the nearest name.

Each of these was silently ignored, and the run reported "ok": ``[actuator]`` switched the
actuator limits off, ``amplitud`` set the disturbance to zero, ``[intial]`` started from
zero, ``samlpes = 3`` ran one sample.
"""
import pytest

from fwmav.errors import ConfigError
from fwmav.scenarios.model import DATA_DIR, load_scenario
from fwmav.sweep.spec import load_spec
from fwmav.vehicle.model import load_vehicle


@pytest.mark.parametrize("name, old, new, message", [
    ("realistic-pd", "[actuators]", "[actuator]",
     "[actuator]: unknown table; did you mean [actuators]?"),
    ("paper-pd", "amplitude = 10.0", "amplitud = 10.0",
     "[disturbance.attitude]: unknown key 'amplitud'; did you mean 'amplitude'?"),
    ("paper-pd", "[initial]", "[intial]", "[intial]: unknown table; did you mean [initial]?"),
    ("realistic-pd", "[disturbance.attitude.gust]", "[disturbance.attitude.gusts]",
     "[disturbance.attitude.gusts]: unknown table; did you mean [disturbance.attitude.gust]?"),
    ("paper-nn-full-state", "sigma = 0.02", "sigmma = 0.02",
     "[attitude.network]: unknown key 'sigmma'; did you mean 'sigma'?"),
    ("paper-pd", "controller = \"pd\"", "controler = \"pd\"",
     "[attitude]: unknown key 'controler'; did you mean 'controller'?"),
])
def test_a_misspelt_scenario_key_or_table_is_refused_with_the_nearest_name(
        scenario_file, name, old, new, message):
    path = scenario_file(name, old, new)
    with pytest.raises(ConfigError) as exc:
        load_scenario(path)
    assert str(exc.value).startswith(f"{path}: {message}")


def test_a_key_of_another_controller_is_refused_and_says_whose_it_is(scenario_file):
    path = scenario_file("paper-pd", "Kd = 0.5", "Kd = 0.5\nK1 = 300.0")
    with pytest.raises(ConfigError, match=r"\[attitude\]: unknown key 'K1' for controller = "
                                          r"\"pd\" \(a key of \"model-based\""):
        load_scenario(path)
    high_gain = scenario_file("paper-nn-full-state", "[position]",
                              "[attitude.high_gain_observer]\nlambda = 2.0\n\n[position]")
    with pytest.raises(ConfigError, match="unknown table"):
        load_scenario(high_gain)


def test_a_misspelt_vehicle_key_is_refused(tmp_path):
    path = tmp_path / "v.toml"
    path.write_text("[vehicle]\nmass = 1.0\ngravty = 1.6\ninertia = 1.0\n")
    with pytest.raises(ConfigError, match=r"\[vehicle\]: unknown key 'gravty'; did you mean "
                                          r"'gravity'\?"):
        load_vehicle(path)


def test_a_misspelt_sweep_key_is_refused(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text('[sweep]\nscenarios = ["paper-pd"]\nmode = "random"\nsamlpes = 3\n'
                    '[parameters."sensors.seed"]\nintegers = [0, 10]\n')
    with pytest.raises(ConfigError, match=r"\[sweep\]: unknown key 'samlpes'; did you mean "
                                          r"'samples'\?"):
        load_spec(path)


@pytest.mark.parametrize("overrides, message", [
    ({"attitude.Kpx": 1.0}, "no field 'attitude.Kpx' for a pd scenario .*did you mean "
                            "'attitude.Kp'"),
    ({"attitude.K1": 1.0}, "no field 'attitude.K1' for a pd scenario: it is a field of "
                           "model-based"),
    ({"disturbance.attitude.amplitud": 1.0}, "did you mean 'disturbance.attitude.amplitude'"),
])
def test_a_misspelt_param_is_refused_with_the_nearest_field(overrides, message):
    with pytest.raises(ConfigError, match=message):
        load_scenario("paper-pd", overrides)


@pytest.mark.parametrize("name, near", [
    ("attitude.epsilon", "attitude.high_gain_observer.epsilon"),     # was 'attitude.K2'
    ("attitude.gamma", "attitude.network.gamma"),
])
def test_a_param_in_the_wrong_table_is_pointed_to_the_field_of_that_name(name, near):
    with pytest.raises(ConfigError, match=f"did you mean '{near}'"):
        load_scenario("paper-nn-output-feedback", {name: 1.0})


def test_a_key_in_the_wrong_case_is_pointed_to_its_declared_name(tmp_path):
    path = tmp_path / "s.toml"
    text = (DATA_DIR / "paper-model-based.toml").read_text().replace("\nK1 = ", "\nk1 = ", 1)
    path.write_text(text)
    with pytest.raises(ConfigError, match=r"unknown key 'k1'; did you mean 'K1'\?"):
        load_scenario(path)
    with pytest.raises(ConfigError, match=r"did you mean 'attitude.K1'"):
        load_scenario("paper-model-based", {"attitude.k1": 300.0})
