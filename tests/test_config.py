"""Finding data files: shipped names, paths, and names that cannot be paths."""
import os

import pytest

from fwmav.config import read_toml, resolve_data_file
from fwmav.errors import ConfigError
from fwmav.scenarios.model import DATA_DIR


def test_a_directory_named_like_a_shipped_file_does_not_hide_it(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "paper-pd").mkdir()
    assert resolve_data_file("paper-pd", DATA_DIR, "scenario") == DATA_DIR / "paper-pd.toml"


@pytest.mark.parametrize("name, message", [
    ("", "empty scenario name"),
    ("   ", "empty scenario name"),
    ("a" * 5000, "not a usable path"),
    ("x\x00y", "scenario"),
    (3, "a shipped name or a path"),
    (None, "a shipped name or a path"),
    ("nosuch", "unknown scenario 'nosuch' .shipped: .*paper-model-based"),
    ("dir/nosuch", "does not exist"),
])
def test_a_name_that_is_neither_shipped_nor_a_file_is_one_config_error(name, message):
    with pytest.raises(ConfigError, match=message):
        resolve_data_file(name, DATA_DIR, "scenario")


def test_a_directory_or_a_device_is_not_taken_for_a_missing_file(tmp_path):
    with pytest.raises(ConfigError, match="a directory, not a TOML file"):
        resolve_data_file(str(tmp_path), DATA_DIR, "scenario")
    if os.path.exists("/dev/null"):
        with pytest.raises(ConfigError, match="not a regular file"):
            resolve_data_file("/dev/null", DATA_DIR, "scenario")


def test_a_file_nested_too_deeply_for_the_parser_is_one_config_error(tmp_path):
    path = tmp_path / "deep.toml"
    path.write_text("[vehicle]\nmass = 1\ninertia = " + "[" * 5000 + "]" * 5000 + "\n")
    with pytest.raises(ConfigError, match="nested too deeply"):
        read_toml(path)


def test_a_copy_of_a_shipped_file_is_named_by_its_own_file(tmp_path):
    from fwmav.scenarios.model import DATA_DIR as SCENARIOS, load_scenario
    from fwmav.vehicle.model import DATA_DIR as VEHICLES, load_vehicle
    (tmp_path / "mine.toml").write_text((SCENARIOS / "paper-pd.toml").read_text())
    (tmp_path / "my-robot.toml").write_text((VEHICLES / "hummingbird-robot.toml").read_text())
    assert load_scenario(tmp_path / "mine.toml").name == "mine"
    assert load_vehicle(tmp_path / "my-robot.toml").name == "my-robot"
    assert load_scenario("paper-pd").name == "paper-pd"
    assert load_vehicle("hummingbird-robot").name == "hummingbird-robot"
    text = (SCENARIOS / "paper-pd.toml").read_text().replace('name = "paper-pd"',
                                                             'name = "my-pd"')
    (tmp_path / "renamed.toml").write_text(text)
    assert load_scenario(tmp_path / "renamed.toml").name == "my-pd"   # a name of its own
