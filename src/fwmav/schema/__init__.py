"""The file formats of fwmav, declared once: vehicle, scenario and sweep files.

Each format is a tree of pydantic v2 models (:mod:`.vehicle`, :mod:`.scenario` with
:mod:`.realism`, :mod:`.sweep`); the records the rest of fwmav uses (``Vehicle``,
``Scenario``, ``SweepSpec``) are built from the validated models. ``--param`` names,
sweep parameter names, the list of attitude controllers (:mod:`.fields`) and
docs/file-formats.md (:func:`reference_markdown`) are all read from these declarations.

Why pydantic v2: it is widely used and well kept (a compiled core, regular releases); its
strict mode refuses a string or boolean where a number belongs while taking an integer
for a float, as TOML needs; ``extra="forbid"`` refuses every key a table does not declare;
its errors carry the exact location (table path and key), which :mod:`.messages` turns
into one line naming the file, the table, the key and the nearest valid name; and
tagged unions express that the keys of ``[attitude]`` depend on its ``controller``. The
same declarations give a JSON schema (:func:`json_schema`) for editors and documentation.
Models are built on first use (``defer_build``), so importing this package costs little
more than importing pydantic.
"""
from .base import (Count, Matrix, NonNegative, NonNegativeVector, Positive, PositiveVector,
                   SPDMatrix, Table, Tolerance, Vector, matrix, vector)
from .fields import (ATTITUDE_CONTROLLERS, scenario_fields, scenario_tables, value_problem,
                     vehicle_fields)
from .messages import validate

__all__ = ["ATTITUDE_CONTROLLERS", "Count", "Matrix", "NonNegative", "NonNegativeVector",
           "Positive", "PositiveVector", "SPDMatrix", "Table", "Tolerance", "Vector", "matrix", "vector", "file_model", "json_schema", "reference_markdown",
           "scenario_fields", "scenario_tables", "validate", "value_problem", "vehicle_fields"]


def file_model(kind):
    """The model of a whole file: ``"vehicle"``, ``"scenario"`` or ``"sweep"``."""
    from .scenario import ScenarioFile
    from .sweep import SweepFile
    from .vehicle import VehicleFile
    return {"vehicle": VehicleFile, "scenario": ScenarioFile, "sweep": SweepFile}[kind]


def json_schema(kind):
    """The JSON schema of a file format (``"vehicle"``, ``"scenario"``, ``"sweep"``)."""
    return file_model(kind).model_json_schema(by_alias=True)


def reference_markdown():
    """docs/file-formats.md: every field of every file format with type, default, meaning."""
    from .reference import reference_markdown as render
    return render()
