"""A file that is not TOML text, a table given as a value, ``--param attitude=3``: one message
on stderr and exit code 2 (each ended with a traceback before)."""
import subprocess
import sys

import pytest

from fwmav.cli import main
from fwmav.errors import ConfigError
from fwmav.scenarios.model import DATA_DIR, load_scenario
from fwmav.vehicle.model import load_vehicle


def paper_pd_with_attitude(value):
    text = (DATA_DIR / "paper-pd.toml").read_text()
    start, end = text.index("[attitude]"), text.index("[position]")
    return f"attitude = {value}\n" + text[:start] + text[end:]


@pytest.mark.parametrize("content, message", [
    (b"\x89PNG\r\n\x1a\n\x00\x00\xff\xfe", "not a UTF-8 text file"),
    ('[scenario]\nname = "café"\n'.encode("latin-1"), "not a UTF-8 text file"),
    (b"[scenario\n", "malformed TOML"),
    (paper_pd_with_attitude(3).encode(), r"\[attitude\] must be a table, got 3"),
    (b"scenario = 5\n", r"\[scenario\] must be a table, got 5"),
])
def test_a_scenario_file_that_cannot_be_read_as_a_scenario_is_one_config_error(
        tmp_path, content, message):
    path = tmp_path / "bad.toml"
    path.write_bytes(content)
    with pytest.raises(ConfigError, match=message):
        load_scenario(path)


@pytest.mark.parametrize("content, message", [
    (b"vehicle = 5\n", r"\[vehicle\] must be a table, got 5"),
    (b"[vehicle]\nmass = 1.0\ninertia = 1.0\nwing = 3\n", r"\[vehicle.wing\] must be a table"),
    (b"\xff\xfe[\x00v\x00", "not a UTF-8 text file"),
])
def test_a_vehicle_file_that_cannot_be_read_as_a_vehicle_is_one_config_error(
        tmp_path, content, message):
    path = tmp_path / "bad.toml"
    path.write_bytes(content)
    with pytest.raises(ConfigError, match=message):
        load_vehicle(path)


@pytest.mark.parametrize("overrides, message", [
    ({"attitude": 3}, "cannot set 'attitude': it is a table"),
    ({"disturbance.attitude": 1.0}, "cannot set 'disturbance.attitude': it is a table"),
    ({"attitude.Kp.x": 1.0}, "no field 'attitude.Kp.x'"),
])
def test_setting_a_table_to_a_value_is_one_config_error(overrides, message):
    with pytest.raises(ConfigError, match=message):
        load_scenario("paper-pd", overrides)


def test_simulate_ends_with_one_message_and_exit_2_for_each_malformed_input(tmp_path, capsys):
    binary = tmp_path / "binary.toml"
    binary.write_bytes(b"\x00\x01\x02\xff")
    vehicle = tmp_path / "vehicle.toml"
    vehicle.write_text("vehicle = 5\n")
    table = tmp_path / "table.toml"
    table.write_text(paper_pd_with_attitude(3))
    for args in ([str(binary)], ["paper-pd", "--vehicle", str(vehicle)], [str(table)],
                 ["paper-pd", "--param", "attitude=3"]):
        assert main(["simulate", *args, "--out", str(tmp_path / "out")]) == 2
        err = capsys.readouterr().err
        assert err.startswith("fwmav: error: ") and len(err.strip().splitlines()) == 1, err


def test_the_installed_command_refuses_a_table_set_to_a_value_with_exit_2(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "fwmav.cli", "simulate", "paper-pd", "--param",
                           "attitude=3", "--out", str(tmp_path)], capture_output=True, text=True)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert proc.stderr.strip().splitlines() == [
        f"fwmav: error: {DATA_DIR / 'paper-pd.toml'}: cannot set 'attitude': it is a table, "
        "not a value; set its fields, e.g. 'attitude.Kp'"]


def test_an_inertia_that_overflows_with_its_scale_is_one_config_error(tmp_path):
    path = tmp_path / "v.toml"
    path.write_text("[vehicle]\nmass = 1.0\ninertia = 1e308\ninertia_scale = 1e10\n")
    with pytest.raises(ConfigError, match=r"\[vehicle\] inertia must be finite in double "
                                          r"precision"):
        load_vehicle(path)


def test_a_param_value_that_smuggles_in_more_toml_is_refused():
    from fwmav.cli.commands import _parameters
    with pytest.raises(ConfigError, match="is not a TOML value"):
        _parameters(["attitude.Kp=1\n[attitude]\nKd=-1"])
    with pytest.raises(ConfigError, match="is not a TOML value"):
        _parameters(["attitude.Kp=" + "[" * 5000 + "]" * 5000])


def test_every_problem_of_a_file_is_listed_at_once(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('[scenario]\nduraton = 3\nrtol = -1\n[attitude]\ncontroller = "pd"\n'
                    'Kp = "a"\n')
    with pytest.raises(ConfigError) as info:
        load_scenario(path)
    first, *problems = str(info.value).splitlines()
    assert first == f"{path}: 5 problems:"
    assert "unknown key 'duraton'; did you mean 'duration'?" in problems[0]
    assert any("rtol" in p for p in problems) and any("Kp" in p for p in problems)
    assert any("missing field 'Kd'" in p for p in problems)
    assert any("missing table [position]" in p for p in problems)
