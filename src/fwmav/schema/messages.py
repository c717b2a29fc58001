"""pydantic's ValidationError as one :class:`~fwmav.errors.ConfigError` line.

The line names the file, the table and the key, in TOML's words::

    paper-pd.toml: [actuator]: unknown table; did you mean [actuators]?
    paper-pd.toml: [disturbance.attitude]: unknown key 'amplitud'; did you mean 'amplitude'?
    paper-pd.toml: [attitude] Kp must be positive definite (smallest eigenvalue -1)

The nearest valid name is looked up (:func:`difflib.get_close_matches`) among the keys
the declaration has at that place.
"""
import difflib
import typing

from pydantic import ValidationError

from ..errors import ConfigError
from .base import toml_text, value_message
from .tree import Mapping, Tagged, closest, is_table, keys, table_kind


def validate(model, data, source):
    """``model`` validated from parsed TOML ``data``; :class:`ConfigError` naming ``source``."""
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(describe(exc.errors(), model, source)) from None


def describe(errors, model, source):
    """Every error, one line each, the likeliest cause first.

    Unknown keys come first, and among them those close to a valid name: a misspelt key
    is reported as the misspelling (with the name it is close to), not as the missing field
    nor as the keys it made unknown (a misspelt ``controller`` leaves its table's own keys
    unknown to the default controller's table).
    """
    lines = [(e["type"] != "extra_forbidden", _one(e, model)) for e in errors]
    lines.sort(key=lambda item: (item[0], "did you mean" not in item[1]))
    seen = list(dict.fromkeys(line for _, line in lines))
    if len(seen) == 1:
        return f"{source}: {seen[0]}"
    return f"{source}: {len(seen)} problems:\n" + "\n".join(f"  {line}" for line in seen)


def table_name(path):
    """``["parameters", "attitude.K1"]`` -> ``parameters."attitude.K1"``."""
    return ".".join(f'"{p}"' if "." in str(p) or " " in str(p) else str(p) for p in path)


def suggestion(name, candidates, where=(), tables=()):
    """``; did you mean 'x'?`` (``[t.x]`` for a table), or the valid names if none is close."""
    if not candidates:
        return ""
    c = closest(name, candidates)
    if c is not None:
        return f"; did you mean {f'[{table_name([*where, c])}]' if c in tables else repr(c)}?"
    return f" (valid: {', '.join(candidates)})"


def _walk(model, loc):
    """Follow ``loc`` through the declaration: (table path, table there, tagged, rest of loc).

    ``tagged`` is the :class:`Tagged` the table was chosen from (or None).
    """
    path, current, tagged, i = [], model, None, 0
    while i < len(loc) and isinstance(current, type):
        field = keys(current).get(loc[i])
        kind = None if field is None else table_kind(field)
        if kind is None:
            break
        path.append(loc[i])
        i += 1
        tagged = None
        if isinstance(kind, Tagged):
            if i < len(loc) and loc[i] in kind.members:
                current, tagged = kind.members[loc[i]], kind
                i += 1
            else:
                current, tagged = None, kind
        elif isinstance(kind, Mapping):
            if i < len(loc):
                path.append(loc[i])
                i += 1
            current = kind.value
        else:
            current = kind
    return path, current, tagged, tuple(loc[i:])


def _one(error, model):
    path, table, tagged, rest = _walk(model, error["loc"])
    where = f"[{table_name(path)}]" if path else "the top level"
    kind, got = error["type"], error.get("input")
    if kind == "extra_forbidden":
        key = rest[0]
        names = list(keys(table))
        tables = [k for k, f in keys(table).items() if is_table(f)]
        hint = suggestion(key, names, path, tables)
        if tagged is not None:
            own = toml_text(typing.get_args(keys(table)[tagged.tag].annotation)[0])
            others = [t for t, m in tagged.members.items() if key in keys(m) and m is not table]
            if others:
                hint = (f" for {tagged.tag} = {own} (a key of "
                        f"{', '.join(map(toml_text, others))})")
        if isinstance(got, dict):
            return f"[{table_name([*path, key])}]: unknown table{hint}"
        return f"{where}: unknown key {key!r}{hint}"
    if kind == "missing":
        return f"missing table {where}" if not rest else \
            f"{where}: missing field {rest[0]!r}"
    if kind == "union_tag_not_found":
        near = difflib.get_close_matches(tagged.tag, list(got), n=1) if isinstance(got, dict) \
            else []
        if near:
            return f"{where}: unknown key {near[0]!r}; did you mean {tagged.tag!r}?"
        return f"{where}: missing field {tagged.tag!r} (one of {_tags(tagged)})"
    if kind == "union_tag_invalid":
        value = got.get(tagged.tag, error["ctx"]["tag"]) if isinstance(got, dict) else \
            error["ctx"]["tag"]                  # pydantic gives the tag as text
        return f"{where} {tagged.tag} must be one of {_tags(tagged)}; got {toml_text(value)}"
    if kind in ("model_type", "model_attributes_type", "dict_type") and not rest:
        return f"{where} must be a table, got {toml_text(got)}"
    name = "".join(f"[{r}]" if isinstance(r, int) else (f" {r}" if j == 0 else f".{r}")
                   for j, r in enumerate(rest))
    return f"{where}{name} {value_message(error)}" if path or name else value_message(error)


def _tags(tagged):
    return ", ".join(map(toml_text, tagged.members))
