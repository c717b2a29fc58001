"""``fwmav fields SCENARIO``: every name ``--param`` (and a sweep) may set on a scenario, with
its type, its value in the file (or its default) and its unit and meaning."""
from ..errors import ConfigError


def add_parser(sub):
    p = sub.add_parser("fields", help="list every --param name of a scenario, with its type, "
                                      "value and unit")
    p.add_argument("scenario", help="a shipped scenario or the path of a scenario file")
    p.set_defaults(func=cmd_fields)


def rows(scenario):
    """``(name, type, value, description)`` of each field of ``scenario`` (a name or path):
    the value the file gives, else ``default …``."""
    from ..config import read_toml, resolve_data_file
    from ..scenarios.model import DATA_DIR, load_scenario
    from ..schema.base import toml_text
    from ..schema.fields import scenario_fields
    from ..schema.reference import type_text
    components = load_scenario(scenario).components
    data = read_toml(resolve_data_file(scenario, DATA_DIR, "scenario"))
    out = []
    for name, field in scenario_fields(*components).items():
        value = _lookup(data, name.split("."))
        if value is _MISSING:
            value = ("required" if field.is_required()
                     else f"default {'none' if field.default is None else toml_text(field.default)}")
        else:
            value = toml_text(value)
        out.append((name, type_text(field.annotation, field.metadata), value,
                    field.description or ""))
    return out


_MISSING = object()


def _lookup(data, path):
    for key in path:
        if not isinstance(data, dict) or key not in data:
            return _MISSING
        data = data[key]
    return data


def cmd_fields(args):
    table = rows(args.scenario)
    if not table:
        raise ConfigError(f"{args.scenario}: no fields")
    width = max(len(name) for name, *_ in table)
    for name, kind, value, description in table:
        value = value if len(value) <= 40 else value[:39] + "…"
        print(f"{name:<{width}}  {value:<24}  {kind}; {description}".rstrip("; "))
    return 0
