"""No string or boolean where a number belongs; an integer is a number (TOML: ``K1 = 500``)."""
import numpy as np
import pytest

from fwmav.errors import ConfigError
from fwmav.scenarios.model import load_scenario
from fwmav.sweep.spec import load_spec


@pytest.mark.parametrize("overrides, message", [
    ({"scenario.duration": "20"}, r"\[scenario\] duration must be a number, got \"20\""),
    ({"scenario.duration": True}, r"\[scenario\] duration must be a number, got true"),
    ({"attitude.Kd": True}, r"\[attitude\] Kd must be a number, a list of 3 or a 3x3 list"),
    ({"reference.attitude.amplitude": ["0.2", 0.2, 0.2]}, r"\[reference.attitude\] amplitude "
                                                          r"must be a number or a list of 3"),
    ({"initial.attitude": True}, r"\[initial\] attitude must be a number or a list of 3"),
    ({"control.sample_rate": "1000"}, r"\[control\] sample_rate must be a number"),
    ({"control.sample_rate": 1000.0, "sensors.seed": 1.0}, r"seed must be an integer, got 1.0"),
    ({"model_error.mass_scale": float("nan")}, r"mass_scale must be finite"),
    ({"scenario.name": 5}, r"\[scenario\] name must be a string, got 5"),
])
def test_a_value_of_the_wrong_type_is_refused(overrides, message):
    with pytest.raises(ConfigError, match=message):
        load_scenario("paper-pd", overrides)


def test_an_integer_is_a_number_and_a_number_a_vector_or_matrix():
    sc = load_scenario("paper-pd", {"attitude.Kp": 30000, "initial.attitude": [0, 0, 1],
                                    "scenario.duration": 5})
    np.testing.assert_array_equal(sc.attitude_gains["Kp"], 30000.0 * np.eye(3))
    assert sc.initial.dtype == float and sc.initial[2] == 1.0 and sc.duration == 5.0
    assert isinstance(sc.duration, float)


def sweep(tmp_path, name, body):
    path = tmp_path / "s.toml"
    path.write_text(f'[sweep]\nscenarios = ["{name}"]\n[parameters."{body[0]}"]\n{body[1]}\n')
    return path


def test_sweep_values_are_checked_against_the_field_type_at_load_time(tmp_path):
    ok = sweep(tmp_path, "paper-nn-output-feedback",
               ("attitude.high_gain_observer.epsilon", 'values = ["auto", 1e-3]'))
    assert len(load_spec(ok).runs()) == 2
    bad = sweep(tmp_path, "paper-model-based", ("attitude.K1", 'values = [300.0, "x"]'))
    with pytest.raises(ConfigError, match=r"attitude.K1 must be a number"):
        load_spec(bad)
    seed = sweep(tmp_path, "paper-pd", ("sensors.seed", "values = [1, 2.5]"))
    with pytest.raises(ConfigError, match=r"sensors.seed must be an integer"):
        load_spec(seed)


def test_a_drawn_sweep_parameter_is_checked_at_the_centre_of_its_distribution(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text('[sweep]\nscenarios = ["paper-pd"]\nmode = "random"\nsamples = 2\n'
                    '[parameters."attitude.Kp"]\nuniform = [-3.0, -1.0]\n')
    with pytest.raises(ConfigError, match=r"uniform \(its centre\): attitude.Kp must be "
                                          r"positive definite"):
        load_spec(path)


@pytest.mark.parametrize("scenario, field, value, words", [
    ("paper-nn-output-feedback", "attitude.high_gain_observer.epsilon", "autx", '"auto"'),
    ("paper-nn-full-state", "attitude.nominal_model.inertia", "principle",
     '"principal", "true"'),
])
def test_a_misspelt_word_where_words_or_a_number_belong_is_refused_naming_the_words(
        scenario, field, value, words):
    with pytest.raises(ConfigError, match=rf'must be {words} or a .*, got "{value}"'):
        load_scenario(scenario, {field: value})


def test_a_controller_that_is_not_a_name_is_shown_as_written():
    with pytest.raises(ConfigError, match=r'controller must be one of "pd", .*; got 1$'):
        load_scenario("paper-pd", {"attitude.controller": 1})
