"""The sweep specification: which scenarios, and which fields to vary (see
:mod:`fwmav.sweep.spec` for the runs it lists)."""
from typing import Annotated, Any, Literal, Optional, Union

from annotated_types import Len
from pydantic import Field, model_validator

from .base import Count, Positive, Seed, Shape, Table, Tolerance, one_message, toml_text

Pair = Annotated[list[float], Len(2, 2)]

#: The ways a parameter is given, in the order they are looked for.
DISTRIBUTIONS = ("uniform", "loguniform", "normal", "integers", "values")


class SweepMeta(Table):
    """``[sweep]``: the scenarios, the vehicle and how the runs are chosen."""
    scenarios: Annotated[Union[str, Annotated[list[str], Len(1)]],
                         one_message("a name or a non-empty list of names"),
                         Shape("string or list of strings")] = Field(
        description="scenario names or paths to scenario files")
    vehicle: Optional[str] = Field(None, description="vehicle name or path; none: each "
                                                     "scenario's own ([scenario] vehicle)")
    mode: Literal["grid", "random"] = Field(
        "grid", description="grid: every combination of the parameters' values; random: "
                            "samples draws")
    samples: Count = Field(1, description="random: runs per scenario")
    seed: Seed = Field(0, description="random: seed of the sample")
    duration: Optional[Positive] = Field(None, description="s, overrides the scenarios' "
                                                           "horizon; none: theirs")
    rtol: Optional[Tolerance] = Field(None, description="overrides the scenarios' tolerance; "
                                                       "none: theirs")


class Parameter(Table):
    """``[parameters."<field>"]``: one scenario field (dotted name) or vehicle field
    (``vehicle.`` prefix) and its values; exactly one of the distributions."""
    uniform: Optional[Pair] = Field(None, description="[low, high]")
    loguniform: Optional[Pair] = Field(None, description="[low, high], 0 < low")
    normal: Optional[Pair] = Field(None, description="[mean, standard deviation]")
    integers: Optional[Annotated[list[int], Len(2, 2)]] = Field(
        None, description="[low, high): low inclusive, high exclusive")
    values: Optional[Annotated[list[Any], Len(1)]] = Field(
        None, description="the values (grid), or a uniform choice among them (random)")
    size: Count = Field(1, description="draws per run (e.g. 3: one per axis); not for values")

    @model_validator(mode="after")
    def _one_distribution(self):
        given = [k for k in DISTRIBUTIONS if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError(f"needs exactly one of {', '.join(DISTRIBUTIONS)} (and optionally "
                             f"size), got {', '.join(given) or 'none'}")
        kind = given[0]
        a, b = getattr(self, kind)[:2] if kind != "values" else (0, 0)
        if kind in ("uniform", "integers") and not a < b:
            raise ValueError(f"{kind} needs low < high, got {toml_text([a, b])}")
        if kind == "loguniform" and not 0 < a < b:
            raise ValueError(f"loguniform needs 0 < low < high, got {toml_text([a, b])}")
        if kind == "normal" and not b >= 0:
            raise ValueError("normal needs a non-negative standard deviation")
        if kind == "values" and self.size > 1:
            raise ValueError("size applies to drawn parameters, give lists in values")
        return self

    @property
    def kind(self):
        return next(k for k in DISTRIBUTIONS if getattr(self, k) is not None)


class SweepFile(Table):
    """A sweep specification: ``[sweep]`` and one ``[parameters."<field>"]`` table per field
    to vary. A grid runs every combination of the parameters' ``values``; a random sweep
    draws each parameter ``samples`` times. Both run the same list for every scenario, and
    each parameter must be a field of every scenario (or of the vehicle) with values its
    type accepts (for a distribution: its centre).
    """
    sweep: SweepMeta = Field(description="what to run")
    parameters: dict[str, Parameter] = Field(default_factory=dict,
                                             description="the fields to vary, by dotted name")

    @model_validator(mode="after")
    def _grid_has_values(self):
        if self.sweep.mode == "grid":
            for name, p in self.parameters.items():
                if p.kind != "values":
                    raise ValueError(f'a grid sweep needs \'values = [...]\' in '
                                     f'[parameters."{name}"]')
        return self
