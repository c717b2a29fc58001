"""The free weights of Young's inequality in the Lyapunov analyses of Sec. IV.

The paper bounds every cross term with unit weights, ``xᵀy ≤ ½|x|² + ½|y|²``, and
puts ``½ D̃ᵀD̃`` in ``V``. fwmav keeps the weights free (docs/paper-notes.md,
"Stability conditions for the scenario's own weights"):

- ``a``: every cross term ``−e_2ᵀX`` of ``V̇`` is bounded by
  ``(a/2)|e_2|² + |X|²/(2a)``; ``n`` such terms take ``(n a/2) I`` from ``K_2``.
- ``b``: ``−c D̃ᵀḊ ≤ c[(b/2)|D̃|² + |Ḋ|²/(2b)]``.
- ``c``: ``V`` contains ``(c/2) D̃ᵀD̃``; the ``|D̃|²/(2a)`` of the first bound is then
  ``c·|D̃|²/(2ac)``, so the observer condition loses ``(b/2 + 1/(2ac)) I``.

With ``a = b = c = 1`` these are the paper's (23), (37), (60), (77). The rule that
chooses them (:func:`auto_weights`): every condition keeps half of its supremum
over the weights, at its worst sample, and C is the smallest that allows.
"""
import math
from dataclasses import dataclass

import numpy as np

__all__ = ["YoungWeights", "PAPER", "NONE", "auto_weights", "uses_paper_weights",
           "choose_weights", "condition_tag", "weights_note"]


@dataclass(frozen=True)
class YoungWeights:
    """Weights ``a`` (N·m·s/rad, units of ``K_2``), ``b`` (1/s), ``c`` of one loop.

    ``rule`` is ``"paper"`` (all 1), ``"auto"`` (:func:`auto_weights`) or ``"none"``
    (no weights satisfy the conditions: each condition is then reported at its
    supremum over the weights, and C is infinite).
    """
    a: float
    b: float
    c: float
    rule: str

    @property
    def feasible(self):
        return self.rule != "none"

    def damping_shift(self, terms):
        """``n a/2``: what ``n`` cross terms of ``e_2`` take from ``K_2``."""
        return terms * self.a / 2.0 if self.feasible else 0.0

    @property
    def observer_shift(self):
        """``b/2 + 1/(2ac)``: what the observer condition loses (1 for the paper)."""
        return self.b / 2.0 + 1.0 / (2.0 * self.a * self.c) if self.feasible else 0.0

    def e1_shift(self, c2):
        """``c_2²/a``: what the Coriolis bound of (54) takes from ``P K_1``."""
        return c2 ** 2 / self.a if self.feasible else 0.0

    @property
    def beta_factor(self):
        """``c/(2b)``: the bound contains ``(c/(2b)) βᵀβ`` (½ for the paper)."""
        return self.c / (2.0 * self.b) if self.feasible else math.inf

    def format(self):
        if self.rule == "paper":
            return "a=b=c=1"
        if not self.feasible:
            return "none"
        return f"a={self.a:.3g} b={self.b:.3g} c={self.c:.3g}"


PAPER = YoungWeights(1.0, 1.0, 1.0, "paper")
NONE = YoungWeights(0.0, 0.0, math.inf, "none")


def uses_paper_weights(young, e1_weight):
    """Whether a loop is checked with the paper's unit weights.

    ``young``: ``None`` (the paper's weights if the loop's ``P = I``, else
    :func:`auto_weights`), ``"paper"`` or ``"auto"``.
    """
    if young is None:
        return bool(np.array_equal(np.asarray(e1_weight, dtype=float), np.eye(3)))
    return young == "paper"


def auto_weights(damping, terms, observer, e1=None, c2=0.0):
    """The weights that keep half of each condition's supremum, with C minimal.

    Parameters
    ----------
    damping : float
        Worst case over the envelope of the damping supremum, ``λ_min(K_2 − ½Ṁ_r)``
        (23), ``λ_min(K_2)`` (37), (60), ``λ_min(K_4)`` (77).
    terms : int
        Number ``n`` of cross terms of ``e_2`` bounded with ``a`` (1, 2, 5, 1).
    observer : float
        Worst case of the observer supremum ``λ_min(sym(K M⁻¹))``.
    e1, c2 : float, optional
        (60) only: ``λ_min(sym(P K_1))`` and the Coriolis constant ``c_2``.

    Returns
    -------
    YoungWeights
        ``a = damping/n`` (the damping condition keeps half), raised in (60) to
        ``√(lo·hi)`` (``lo = c_2²/e1``, ``hi = 2 damping/n``, equal relative margins)
        when ``a = hi/2`` would leave the ``e_1`` condition less than half;
        ``b = observer/2`` and ``1/(ac) = observer/2``: the observer condition keeps
        half, and of all such splits this one minimises ``c/(2b)``, i.e. C.
        :data:`NONE` if ``damping ≤ 0`` or ``observer ≤ 0`` (no weights work).
    """
    if not (damping > 0 and observer > 0 and math.isfinite(damping) and math.isfinite(observer)):
        return NONE
    hi = 2.0 * damping / terms
    a = hi / 2.0
    if e1 is not None and e1 > 0 and c2 > 0:
        lo = c2 ** 2 / e1
        if lo > hi / 4.0:
            a = math.sqrt(lo * hi) if lo < hi else a
    b = observer / 2.0
    c = 2.0 / (a * observer)
    return YoungWeights(a, b, c, "auto")


def choose_weights(young, p, *suprema, **kw):
    """The weights of a loop with ``e1_weight`` ``p``, and the form's label.

    :data:`PAPER` if :func:`uses_paper_weights`, else :func:`auto_weights` of
    ``suprema`` and ``kw``; the form is ``"paper"`` only for unit weights and ``P = I``.
    """
    if uses_paper_weights(young, p):
        return PAPER, ("paper" if np.array_equal(p, np.eye(3)) else "weighted")
    return auto_weights(*suprema, **kw), "weighted"


def condition_tag(w, form, used, extra=""):
    """Keyword arguments ``form``, ``weights`` of a condition that uses ``used`` ("a", "abc")."""
    if w.rule == "paper":
        text = "a=b=c=1" if used else ""
    elif not w.feasible:
        text = "none" if used else ""
    else:
        text = {"a": f"a={w.a:.3g}", "abc": w.format()}.get(used, "")
    return {"form": form, "weights": text + extra}


RULES = {"paper": "the paper's unit weights",
         "auto": "each condition keeps half its supremum over the weights at its worst sample, "
                 "C minimal (fwmav.analysis.young.auto_weights)",
         "none": "no weights satisfy the conditions: each margin is its supremum over the "
                 "weights, C infinite"}


def weights_note(loop, w, p):
    """The report's line on the Young weights of ``loop`` and the rule that chose them."""
    pw = "P = I" if np.array_equal(p, np.eye(3)) else "P = e1_weight != I"
    return (f"{loop}: {pw}, V = 1/2 e1' P e1 + ... + c/2 |D~|^2, Young weights {w.format()} "
            f"({RULES[w.rule]}); rates and bounds use these weights")
