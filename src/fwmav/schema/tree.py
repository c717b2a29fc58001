"""Walking a declaration: its tables, their keys and the dotted names of its fields.

Everything that names a field (``--param``, sweep parameters, the messages about unknown
keys, docs/file-formats.md) asks these functions, so the names come from the one
declaration of each file format.
"""
import difflib
import types
import typing
from dataclasses import dataclass

from .base import Table


@dataclass(frozen=True)
class Tagged:
    """A table whose keys depend on one of them (``[attitude]`` and its ``controller``)."""
    tag: str
    members: dict           # tag value -> Table subclass


@dataclass(frozen=True)
class Mapping:
    """A table of tables under free names (``[parameters."attitude.K1"]``)."""
    value: type


def _strip(annotation):
    """The annotation without ``Annotated[...]`` and ``Optional[...]``."""
    while typing.get_origin(annotation) is typing.Annotated:
        annotation = typing.get_args(annotation)[0]
    if typing.get_origin(annotation) in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(annotation) if a is not type(None)]
        if len(args) == 1:
            return _strip(args[0])
    return annotation


def table_kind(field):
    """What a field holds: a :class:`Table` subclass, a :class:`Tagged`, a :class:`Mapping`,
    or None for a value."""
    annotation = _strip(field.annotation)
    if isinstance(annotation, type) and issubclass(annotation, Table):
        return annotation
    if field.discriminator or getattr(field, "_discriminator", None):
        members = [_strip(a) for a in typing.get_args(annotation)]
        tag = field.discriminator
        return Tagged(tag, {typing.get_args(m.model_fields[tag].annotation)[0]: m
                            for m in members})
    if typing.get_origin(annotation) is dict:
        value = _strip(typing.get_args(annotation)[1])
        if isinstance(value, type) and issubclass(value, Table):
            return Mapping(value)
    return None


def keys(model):
    """The keys a table declares (aliases where given), in order, with their fields."""
    return {f.alias or name: f for name, f in model.model_fields.items()}


def is_table(field):
    return table_kind(field) is not None


def leaves(model, choose=None, prefix=""):
    """Every value field under ``model`` by dotted name, as ``{name: FieldInfo}``.

    ``choose(tagged)`` picks the member of a :class:`Tagged` table (e.g. by the file's
    ``controller``); without it, or when it returns None, only the tag is listed.
    """
    out = {}
    for key, field in keys(model).items():
        kind, name = table_kind(field), prefix + key
        if kind is None:
            out[name] = field
        elif isinstance(kind, Tagged):
            member = choose(kind) if choose else None
            if member is None:
                out[f"{name}.{kind.tag}"] = next(iter(kind.members.values())).model_fields[
                    kind.tag]
            else:
                out.update(leaves(member, choose, name + "."))
        elif isinstance(kind, type):
            out.update(leaves(kind, choose, name + "."))
    return out


def tables(model, choose=None, prefix=""):
    """Every table under ``model`` by dotted name (the names a user may not set to a value)."""
    out = set()
    for key, field in keys(model).items():
        kind, name = table_kind(field), prefix + key
        if isinstance(kind, Tagged):
            out.add(name)
            member = choose(kind) if choose else None
            if member is not None:
                out |= tables(member, choose, name + ".")
        elif isinstance(kind, (type, Mapping)):
            out.add(name)
            if isinstance(kind, type):
                out |= tables(kind, choose, name + ".")
    return out


def closest(name, candidates):
    """The candidate nearest to ``name``: one that differs only in case (``k1`` -> ``K1``),
    else the nearest by :func:`difflib.get_close_matches`; None if none is near."""
    candidates = list(candidates)
    same = [c for c in candidates if c.lower() == str(name).lower()]
    if same:
        return same[0]
    close = difflib.get_close_matches(str(name), candidates, n=1)
    return close[0] if close else None
