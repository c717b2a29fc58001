"""The report of :func:`fwmav.analysis.stability.check`: conditions, rates, bounds.

Plain records and their text form; the evaluation itself is in
:mod:`fwmav.analysis.stability`.
"""
import math
from dataclasses import dataclass, field

CONTROLLER_EQUATION = {"pd": "(81)", "model-based": "(18)", "nn-full-state": "(24)",
                       "nn-output-feedback": "(46)"}
RATE_EQUATION = {"rho0": "(21)", "rho1": "(35)", "rho2": "(58)", "rho3": "(75)"}
BOUND_EQUATION = {"C0": "(22)", "C1": "(36)", "C1_known": "(36)", "C2": "(59)",
                  "C2_known": "(59)", "C3": "(76)", "C0/rho0": "(83)", "C3/rho3": "(83)"}


@dataclass(frozen=True)
class EnvelopeState:
    """A state of the reference envelope: time (s), angles ``x_r1d`` (rad), rates ``ẋ_r1d``."""
    t: float
    angles: tuple
    rates: tuple

    def format(self):
        deg = ", ".join(f"{math.degrees(a):.1f}" for a in self.angles)
        return f"t={self.t:.4g} s, angles=({deg}) deg"


@dataclass(frozen=True)
class Condition:
    """One inequality of the paper, evaluated over the envelope.

    ``margin`` is the λ_min value of the inequality at its worst case (positive =
    holds); ``worst`` is where that occurs, ``None`` if the condition does not depend
    on the state. ``implicit`` marks premises the paper does not state (decision 2).
    ``form`` is ``"paper"`` (the inequality as printed: ``P = I``, unit Young
    weights) or ``"weighted"`` (the scenario's ``P`` and the Young weights
    ``weights``, :mod:`fwmav.analysis.young`; decision 15).
    """
    loop: str
    equation: str
    name: str
    expression: str
    margin: float
    worst: EnvelopeState | None = None
    implicit: bool = False
    form: str = "paper"
    weights: str = ""

    @property
    def holds(self):
        return bool(self.margin > 0)


@dataclass(frozen=True)
class StabilityReport:
    """Result of :func:`check`.

    ``conditions``: :class:`Condition` list (attitude first, then position (77));
    ``rates``: worst-case ρ over the envelope (``rho0``…``rho3``); ``bounds``: C0…C3,
    ``None`` where not computable, with ``C1_known``/``C2_known`` (computable parts)
    and ``C0/rho0``, ``C3/rho3`` (ultimate bounds of V, (83)); ``assumptions``: the
    decisions and assumed constants, with values; ``unchecked``: loops for which the
    paper states no condition (PD (81)); ``parameters``: the constants used
    (``beta_r``, ``beta_t``, ``psi1``/``psi2``, ``epsilon``, ``h2``, ``c1``, ``c2``).
    """
    scenario: str
    vehicle: str
    attitude_controller: str
    conditions: list
    rates: dict
    bounds: dict
    assumptions: list
    unchecked: list = field(default_factory=list)
    parameters: dict = field(default_factory=dict)
    samples: int = 0
    t_range: tuple = (0.0, 0.0)
    position_controller: str = "model-based"

    @property
    def violated(self):
        """The conditions (stated or implicit) whose margin is not positive."""
        return [c for c in self.conditions if not c.holds]

    def format(self):
        """Plain-text table: one line per condition with margin and OK/VIOLATED, then rates."""
        att = CONTROLLER_EQUATION.get(self.attitude_controller, "")
        lines = [f"stability conditions: {self.scenario} on {self.vehicle} "
                 f"(attitude {' '.join(filter(None, (self.attitude_controller, att)))}, "
                 f"position {self.position_controller}"
                 f"{' (73)' if self.position_controller == 'model-based' else ''})",
                 f"evaluated on the reference envelope: {self.samples} samples over t in "
                 f"[{self.t_range[0]:g}, {self.t_range[1]:g}] s (not the closed-loop trajectory)",
                 "",
                 f"{'loop':<9} {'eq.':<6} {'condition (form used)':<51} {'margin':>11}  "
                 f"{'status':<8}  {'Young weights':<37} worst case"]
        for c in self.conditions:
            eq = c.equation + ("*" if c.implicit else "")
            where = c.worst.format() if c.worst is not None else "state-independent"
            lines.append(f"{c.loop:<9} {eq:<6} {c.name:<51} {c.margin:>11.4g}  "
                         f"{'OK' if c.holds else 'VIOLATED':<8}  {c.weights or '-':<37} {where}")
        for u in self.unchecked:
            lines.append(f"{'position' if u.startswith('position') else 'attitude':<9} "
                         f"{'':<6} {u}")
        if any(c.implicit for c in self.conditions):
            lines.append("* premise the paper does not state (positive-definite Lyapunov function)")
        forms = sorted({(c.loop, c.form) for c in self.conditions})
        words = {"paper": "the paper's (P = I, Young weights a = b = c = 1)",
                 "weighted": "for the scenario's weight P of -P e1 and the Young weights a, "
                             "b, c shown (docs/paper-notes.md)",
                 "component": "as the controller's component states them (its conditions())"}
        lines += [f"{loop} form: {words[form]}" for loop, form in forms]
        lines += ["", "convergence rates (worst case over the envelope, for the weights used):"]
        lines += [f"  {k:<8} {RATE_EQUATION.get(k, ''):<6} {v:.4g}" for k, v in self.rates.items()]
        lines += ["bounds (for the weights used):"]
        lines += [f"  {k:<8} {BOUND_EQUATION.get(k, ''):<6} "
                  + ("not computable" if v is None else f"{v:.4g}") for k, v in self.bounds.items()]
        lines += ["assumptions:"] + [f"  - {a}" for a in self.assumptions]
        verdict = ("no condition checked" if not self.conditions else
                   "all conditions hold" if not self.violated else
                   f"{len(self.violated)} condition(s) VIOLATED")
        return "\n".join(lines + ["", verdict])
