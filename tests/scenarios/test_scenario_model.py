"""Scenario files: the paper's four simulations as data, and clear errors for bad input."""
import numpy as np
import pytest

from fwmav.errors import ConfigError
from fwmav.scenarios.model import (PAPER_SCENARIOS, load_scenario, scenario_from_dict,
                                   shipped_scenarios)
from fwmav.config import read_toml


def test_paper_scenarios_are_shipped():
    assert set(PAPER_SCENARIOS) <= set(shipped_scenarios())


@pytest.mark.parametrize("name, gains", [
    ("paper-pd", {"Kp": 30000, "Kd": 0.5}),
    ("paper-model-based", {"K1": 500, "K2": 500, "observer_gain": 30}),
    ("paper-nn-full-state", {"K1": 300, "K2": 300, "observer_gain": 50}),
    ("paper-nn-output-feedback", {"K1": 500, "K2": 400, "observer_gain": 20}),
])
def test_attitude_gains_are_those_of_section_v(name, gains):
    sc = load_scenario(name)
    for key, value in gains.items():
        np.testing.assert_array_equal(sc.attitude_gains[key], value * np.eye(3))


@pytest.mark.parametrize("name, k3, k4, kd", [("paper-pd", 500, 500, 10),
                                              ("paper-model-based", 600, 600, 5),
                                              ("paper-nn-full-state", 500, 500, 10),
                                              ("paper-nn-output-feedback", 500, 500, 5)])
def test_position_gains_are_those_of_section_v(name, k3, k4, kd):
    g = load_scenario(name).position_gains
    assert (g["K3"][0, 0], g["K4"][0, 0], g["observer_gain"][0, 0]) == (k3, k4, kd)


@pytest.mark.parametrize("name", PAPER_SCENARIOS)
def test_references_disturbances_and_initial_conditions_follow_eqs_78_to_80(name):
    sc = load_scenario(name)
    np.testing.assert_array_equal(sc.reference[0], [0.2] * 3 + [1.0] * 3)       # amplitudes
    np.testing.assert_allclose(sc.reference[1], [2.0] * 3 + [np.pi] * 3)         # rad/s
    np.testing.assert_array_equal(sc.disturbance[0], [10.0] * 6)
    np.testing.assert_array_equal(sc.disturbance[1], [1.0] * 6)
    np.testing.assert_array_equal(sc.initial, [0.01] * 12)
    assert sc.duration == 20.0
    if sc.attitude_controller.startswith("nn-"):
        np.testing.assert_array_equal(sc.network.sigma, 0.02)
        np.testing.assert_array_equal(sc.network.gamma, 100.0)


def paper_dict(name="paper-model-based"):
    from fwmav.scenarios.model import DATA_DIR
    return read_toml(DATA_DIR / f"{name}.toml")


@pytest.mark.parametrize("section, key, value, message", [
    ("attitude", "K2", -500.0, "positive definite"),
    ("position", "observer_gain", 0.0, "positive definite"),
    ("attitude", "controller", "lqr", "controller must be one of"),
    ("attitude", "K1", "big", "must be a number"),
])
def test_bad_values_raise_config_error_naming_the_field(section, key, value, message):
    data = paper_dict()
    data[section][key] = value
    with pytest.raises(ConfigError, match=message):
        scenario_from_dict(data, "test.toml")


def test_missing_gain_is_reported_by_name():
    data = paper_dict()
    del data["attitude"]["K2"]
    with pytest.raises(ConfigError, match="missing field 'K2'"):
        scenario_from_dict(data, "test.toml")


def test_unknown_scenario_lists_the_shipped_ones():
    with pytest.raises(ConfigError, match="paper-pd"):
        load_scenario("paper-lqr")


def test_malformed_toml_is_a_config_error(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[scenario\nname = 1\n")
    with pytest.raises(ConfigError, match="malformed TOML"):
        load_scenario(bad)
