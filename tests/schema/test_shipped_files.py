"""Every key of every shipped file is declared, and a misspelling of any of them is refused."""
import copy

import pytest

from fwmav.config import read_toml
from fwmav.errors import ConfigError
from fwmav.scenarios.model import DATA_DIR as SCENARIOS, scenario_from_dict
from fwmav.schema import scenario_fields, scenario_tables, vehicle_fields
from fwmav.schema.fields import vehicle_tables
from fwmav.vehicle.model import DATA_DIR as VEHICLES, vehicle_from_dict

FILES = [(p, scenario_from_dict) for p in sorted(SCENARIOS.glob("*.toml"))] + \
        [(p, vehicle_from_dict) for p in sorted(VEHICLES.glob("*.toml"))]


def walk(table, prefix=()):
    """Every (path of keys, value) in parsed TOML, tables included."""
    for key, value in table.items():
        yield (*prefix, key), value
        if isinstance(value, dict):
            yield from walk(value, (*prefix, key))


def declared(path, data, build):
    if build is vehicle_from_dict:
        return set(vehicle_fields()), vehicle_tables()
    components = scenario_from_dict(data, str(path)).components
    return set(scenario_fields(*components)), scenario_tables(*components)


@pytest.mark.parametrize("path, build", FILES, ids=[p.name for p, _ in FILES])
def test_every_key_of_a_shipped_file_is_a_declared_field(path, build):
    data = read_toml(path)
    fields, tables = declared(path, data, build)
    for keys, value in walk(data):
        name = ".".join(keys)
        assert name in (tables if isinstance(value, dict) else fields), name


@pytest.mark.parametrize("path, build", FILES, ids=[p.name for p, _ in FILES])
def test_misspelling_any_key_of_a_shipped_file_is_refused_with_the_right_name(path, build):
    data = read_toml(path)
    build(data, str(path))
    for keys, value in walk(data):
        bad = copy.deepcopy(data)
        parent = bad
        for k in keys[:-1]:
            parent = parent[k]
        parent[keys[-1] + "x"] = parent.pop(keys[-1])
        with pytest.raises(ConfigError) as exc:
            build(bad, str(path))
        message = str(exc.value)
        assert message.startswith(f"{path}: ") and f"{keys[-1]}x" in message, message
        if isinstance(value, dict):
            assert f"unknown table; did you mean [{'.'.join(keys)}]?" in message, message
        else:
            assert f"did you mean {keys[-1]!r}?" in message, message
