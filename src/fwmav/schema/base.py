"""The building blocks of every file format: a strict TOML table and the number types.

A :class:`Table` refuses keys it does not declare and converts nothing: a string or a
boolean is not a number, a float is not an integer (an integer is a number: TOML
writes ``K1 = 500``), and ``inf``/``nan`` are refused. Vectors and matrices keep the
TOML shape they were written in; :func:`vector` and :func:`matrix` turn them into
arrays for the records the rest of fwmav uses.
"""
from dataclasses import dataclass
from typing import Annotated, Union

from annotated_types import Ge, Gt, Le, Len, Lt
from pydantic import AfterValidator, BaseModel, ConfigDict, ValidationError, WrapValidator


class Table(BaseModel):
    """One TOML table: unknown keys refused, strict types, immutable once read."""
    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False, frozen=True,
                              defer_build=True, protected_namespaces=())


@dataclass(frozen=True)
class Shape:
    """How docs/file-formats.md names a type (e.g. ``number or list of 3``)."""
    text: str


def toml_text(value):
    """A value written as in a TOML file (``true``, ``"auto"``, ``[0.1, 2.0]``)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_text(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k} = {toml_text(v)}" for k, v in value.items()) + "}"
    return repr(value)


def one_message(text):
    """Replace the errors of each member of a union by one: ``must be TEXT, got VALUE``."""
    def check(value, handler):
        try:
            return handler(value)
        except ValidationError:
            raise ValueError(f"must be {text}, got {toml_text(value)}") from None
    return WrapValidator(check)


_TYPE_WORDS = {"float_type": "a number", "int_type": "an integer", "bool_type": "true or false",
               "string_type": "a string", "list_type": "a list"}


def value_message(error):
    """The words of one pydantic error about a value, without its location."""
    kind, ctx, got = error["type"], error.get("ctx", {}), toml_text(error.get("input"))
    if kind in _TYPE_WORDS:
        return f"must be {_TYPE_WORDS[kind]}, got {got}"
    if kind == "finite_number":
        return f"must be finite, got {got}"
    if kind == "greater_than":
        return f"must be positive, got {got}" if ctx["gt"] == 0 else \
            f"must be greater than {ctx['gt']}, got {got}"
    if kind == "greater_than_equal":
        return f"must not be negative, got {got}" if ctx["ge"] == 0 else \
            f"must be at least {ctx['ge']}, got {got}"
    if kind == "less_than_equal":
        return f"must be at most {ctx['le']}, got {got}"
    if kind == "less_than":
        return f"must be less than {ctx['lt']}, got {got}"
    if kind == "literal_error":
        return f"must be {ctx['expected']}, got {got}"
    if kind in ("too_short", "too_long"):
        n = ctx.get("min_length") if kind == "too_short" else ctx.get("max_length")
        return (f"must have {'at least' if kind == 'too_short' else 'at most'} {n} "
                f"item{'s' if n != 1 else ''}, got {got}")
    if kind == "value_error":
        return str(ctx.get("error", error["msg"]))
    return error["msg"]


def words_or(words, other):
    """A union of fixed words and another type: strings are checked against ``words``, other
    values get the other type's own message (not one per member of the union)."""
    def check(value, handler):
        if isinstance(value, str):
            if value in words:
                return value
            raise ValueError(f"must be {', '.join(map(toml_text, words))} or {other}, "
                             f"got {toml_text(value)}")
        try:
            return handler(value)
        except ValidationError as exc:
            errors = [e for e in exc.errors() if e["type"] != "literal_error"]
            raise ValueError(value_message(errors[0] if errors else exc.errors()[0])) from None
    return WrapValidator(check)


def vector(value, n=3):
    """A length-``n`` float array from a number (every axis) or a list."""
    import numpy as np              # here, not at import: the schema loads without numpy
    return np.broadcast_to(np.asarray(value, dtype=float), (n,)).copy()


def matrix(value):
    """A 3×3 float array from a number (times I), a list of 3 (diagonal) or a 3×3 list."""
    import numpy as np
    a = np.asarray(value, dtype=float)
    if a.ndim == 0:
        return a * np.eye(3)
    return np.diag(a) if a.ndim == 1 else a


def spd_problem(a):
    """Why the 3×3 matrix ``a`` is not symmetric positive definite, or None."""
    import numpy as np
    if not np.all(np.isfinite(a)):
        return "must be finite in double precision (an entry overflows)"
    if not np.allclose(a, a.T, rtol=1e-12, atol=0.0):
        return "must be symmetric"
    smallest = np.linalg.eigvalsh(a).min()
    if smallest <= 0:
        return f"must be positive definite (smallest eigenvalue {smallest:g})"
    return None


def _elementwise(test, words):
    def check(value):
        if not test(vector(value)):
            raise ValueError(words)
        return value
    return AfterValidator(check)


def _spd(value):
    problem = spd_problem(matrix(value))
    if problem:
        raise ValueError(problem)
    return value


def _increasing(value):
    if not value[0] < value[1]:
        raise ValueError(f"must be increasing, [low, high] with low < high, got {toml_text(value)}")
    return value


Number = float
Positive = Annotated[float, Gt(0)]
NonNegative = Annotated[float, Ge(0)]
#: A relative tolerance of the integrators: from a few hundred units in the last place to 1.
Tolerance = Annotated[float, one_message("a number in [1e-13, 1)"), Ge(1e-13), Lt(1)]
#: TOML's integers are 64-bit; a larger one could not be stored with the results.
_INT64 = Le(2 ** 63 - 1)
Count = Annotated[int, Ge(1), _INT64]
Seed = Annotated[int, Ge(0), _INT64]

_List3 = Annotated[list[float], Len(3, 3)]
Vector = Annotated[Union[float, _List3], one_message("a number or a list of 3 numbers"),
                   Shape("vector")]
PositiveVector = Annotated[Vector, _elementwise(lambda v: (v > 0).all(), "must be positive"),
                           Shape("positive vector")]
NonNegativeVector = Annotated[Vector, _elementwise(lambda v: (v >= 0).all(),
                                                   "must not be negative"),
                              Shape("non-negative vector")]
Matrix = Annotated[Union[float, _List3, Annotated[list[_List3], Len(3, 3)]],
                   one_message("a number, a list of 3 or a 3x3 list of numbers"),
                   Shape("matrix")]
SPDMatrix = Annotated[Matrix, AfterValidator(_spd),
                      Shape("positive-definite matrix")]
Interval = Annotated[list[float], Len(2, 2), AfterValidator(_increasing),
                     Shape("[low, high], low < high")]
