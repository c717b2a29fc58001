"""docs/file-formats.md, rendered from the declarations: every key with its type, default
and meaning (unit first). ``tests/schema`` checks that the committed file is this text."""
import inspect
import types
import typing

from annotated_types import Ge, Gt, Len

from .base import Shape, toml_text
from .tree import Mapping, Tagged, keys, table_kind

INTRO = """# File formats

Generated from the declarations in `src/fwmav/schema` by `fwmav.schema.reference_markdown()`;
do not edit by hand (a test compares this file with the generated text).

Every file is TOML. A key or table that is not listed here is refused, with the nearest valid
name (`[actuator]: unknown table; did you mean [actuators]?`), and so is a value of the wrong
type: a string or a boolean is not a number, a number with a fraction is not an integer (an
integer is a number: `K1 = 500` is `500.0`), `inf` and `nan` are not numbers. A *vector* is a
number (the same on every axis) or a list of 3; a *matrix* is a number (times the identity), a
list of 3 (the diagonal) or a 3x3 list, and a *positive-definite matrix* is also symmetric with
positive eigenvalues (gains, inertias). `--param NAME=VALUE` and the parameters of a sweep name
a field by its dotted path, e.g. `attitude.Kp` or `disturbance.attitude.gust.std`; the fields of
a vehicle file are named `vehicle.mass`, ... in a sweep.
"""

SECTIONS = (
    ("Vehicle files", "vehicle", "Shipped: `src/fwmav/vehicle/data/*.toml`."),
    ("Scenario files", "scenario", "Shipped: `src/fwmav/scenarios/data/*.toml`."),
    ("Sweep specifications", "sweep", "Read by `fwmav sweep SPEC.toml`."),
)

_SCALARS = {float: "number", int: "integer", bool: "boolean", str: "string",
            typing.Any: "value"}


def type_text(annotation, metadata=()):
    """The type of a field in words (``positive number``, ``"pd"``, ``list of 2 numbers``)."""
    shapes = [m for m in metadata if isinstance(m, Shape)]
    if shapes:
        return shapes[-1].text
    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    if origin is typing.Annotated:
        return type_text(args[0], (*annotation.__metadata__, *metadata))
    if origin in (typing.Union, types.UnionType):
        return " or ".join(type_text(a) for a in args if a is not type(None))
    if origin is typing.Literal:
        return " or ".join(f"`{toml_text(a)}`" for a in args)
    if origin is list:
        length = next((m for m in metadata if isinstance(m, Len)), None)
        item = type_text(args[0])
        if length and length.min_length == length.max_length:
            return f"list of {length.min_length} {item}s"
        return f"{'non-empty ' if length else ''}list of {item}s"
    base = _SCALARS.get(annotation, getattr(annotation, "__name__", str(annotation)))
    for m in metadata:
        if isinstance(m, Gt) and m.gt == 0:
            return f"positive {base}"
        if isinstance(m, Ge):
            return f"non-negative {base}" if m.ge == 0 else f"{base} >= {m.ge}"
    return base


def _default(field):
    if field.is_required():
        return "required"
    return "none" if field.default is None else f"`{toml_text(field.default)}`"


def _cell(text):
    return str(text).replace("|", "\\|").replace("\n", " ")


def _doc(model):
    return inspect.cleandoc(model.__doc__ or "")


def _section(model, path, seen, title=None, required=False):
    if (tuple(path), model) in seen:
        return []
    seen.add((tuple(path), model))
    out, rows, subtables = [], [], []
    for key, field in keys(model).items():
        kind = table_kind(field)
        if kind is None:
            rows.append(f"| `{key}` | {_cell(type_text(field.annotation, field.metadata))} | "
                        f"{_cell(_default(field))} | {_cell(field.description or '')} |")
        else:
            subtables.append((key, field, kind))
    if path:
        out += [f"### {title or '[' + '.'.join(path) + ']'}", ""]
        out += [_doc(model) + (" Required." if required else ""), ""]
    if rows:
        out += ["| key | type | default | meaning |", "|---|---|---|---|", *rows, ""]
    for key, field, kind in subtables:
        sub, required = [*path, key], field.is_required()
        if isinstance(kind, Tagged):
            for tag, member in kind.members.items():
                out += _section(member, sub, seen, f"[{'.'.join(sub)}] with {kind.tag} = "
                                                   f"{toml_text(tag)}", required)
        elif isinstance(kind, Mapping):
            out += _section(kind.value, [*sub, '"<field>"'], seen)
        else:
            out += _section(kind, sub, seen, required=required)
    return out


def reference_markdown():
    """The text of docs/file-formats.md."""
    from . import file_model
    lines = [INTRO]
    for title, kind, where in SECTIONS:
        model = file_model(kind)
        lines += [f"## {title}", "", where, "", _doc(model), "", *_section(model, [], set())]
    return "\n".join(lines).rstrip() + "\n"
