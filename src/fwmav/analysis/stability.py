"""The paper's stability conditions, evaluated for a scenario on a vehicle.

>>> from fwmav.analysis.stability import check
>>> report = check("paper-model-based", "unit")       # doctest: +SKIP
>>> print(report.format()); report.violated           # doctest: +SKIP

For the scenario's attitude controller and its position loop, :func:`check`
evaluates the conditions of Sec. IV — (23) model-based (18), (37) full-state NN
(24), (60) output-feedback NN (46), (77) position (73), in the form that holds for
the scenario's weight ``P`` of ``−P e_1`` (decision 15) — with the convergence
rates ρ0 (21), ρ1 (35), ρ2 (58), ρ3 (75) and the bounds C0 (22), C1 (36), C2 (59),
C3 (76). The math is in :mod:`fwmav.analysis.lyapunov`.

**This is the reference envelope, not the closed-loop trajectory.** The conditions
depend on the state through ``M_r(x_r1)``, ``Ṁ_r(x_r1, x_r2)``, ``M_0(x_r1)``; they
are evaluated at ``x_r1 = x_r1d(t)``, ``x_r2 = ẋ_r1d(t)`` of the reference (78)
(the scenario's ``reference`` table) on a uniform grid over ``[0, duration]``
(both ends included, at least 2001 samples and 200 per period of the fastest
attitude reference), and each condition reports its worst case (minimum margin)
and where it occurs. The closed loop leaves this envelope during transients
(e.g. its initial state is not on it), so a margin is a statement about the
states near the reference only.

Decisions (each is stated where it is used; copy them to docs/paper-notes.md):

1. **Non-symmetric matrices.** ``M_r = I_p T``, ``Ṁ_r = I_p Ṫ``, ``K M_r⁻¹``,
   ``K M_0⁻¹`` are not symmetric. The analyses use them only in quadratic forms,
   ``xᵀAx = xᵀ sym(A) x``, so λ_min/λ_max of a matrix are those of its symmetric
   part ``(A + Aᵀ)/2``; in particular ``λ_max(M_r)`` of (21) is ``λ_max(sym M_r)``.
   Norms ``‖·‖`` of matrices are spectral norms.
2. **Implicit premises.** ``V0`` (16) is a Lyapunov function only if
   ``sym(M_r) > 0``; ``V1`` (31), ``V2`` (52) need ``M_0 > 0``. The paper does not
   state these; they are reported as conditions with ``implicit=True`` under the
   equation of the Lyapunov function and count in :attr:`StabilityReport.violated`.
3. **``K(e_r2)``** of (11)–(15), (28)–(30), (49)–(51) is the constant observer gain
   ``K`` (scenario ``attitude.observer_gain``); ``K_d`` of (67)–(77) is
   ``position.observer_gain``.
4. **β is the bound of Ḋ.** Assumption 1 bounds ``D``, but (19), (34), (57), (74)
   use β for ``‖Ḋ‖`` (from ``−D̃ᵀḊ ≤ ½‖D̃‖² + ½‖Ḋ‖²``). For the scenario's
   ``D_i = c_i + A_i sin(ω_i t + φ_i)``, ``|Ḋ_i| ≤ |A_i| ω_i =: β_i``; then
   ``C0 = ½β_rᵀβ_r`` (22) and ``C3 = ½β_tᵀβ_t`` (76).
5. **ψ1 (34)–(37), ψ2 (57)–(60)** are free constants of Young's inequality. The
   observer condition ``λ_min(A) − ‖A‖²/ψ − w > 0`` (``A = K M_0⁻¹``, ``w = 1`` in
   the paper, ``b/2 + 1/(2ac)`` in decision 15) cannot hold for ψ ≤ 4w whatever
   the gains. Default (``psi=None``): ``ψ = 2ψ*`` with ``ψ*`` the smallest ψ for
   which it holds over the whole envelope (the margin is then at least half its
   supremum ``λ_min(sym A) − w``); ψ = ∞ if none works. ``psi=`` overrides.
6. **(35) prints λ_max(M_r)** but V1 (31) weighs ``e_r2`` with ``M_0``; ρ1 uses
   ``λ_max(M_0)``, as (58) does for ρ2.
7. **c1, c2 of (53)–(60).** The paper's step ``C_0(x_r1, x̂_r2)α_r1 −
   C_0(x_r1, x_r2)α_r1 = C_0(x_r1, α_r1)ξ_2`` uses the symmetry
   ``C_0(q, x)y = C_0(q, y)x`` of Property 1, which fwmav's ``C_0`` lacks; by
   linearity the difference is ``C_0(x_r1, ξ_2)α_r1``, bounded by
   ``κ(x_r1)‖ξ_2‖‖α_r1‖`` (:func:`~fwmav.analysis.lyapunov.coriolis_gain`). With
   ``‖ξ_2‖ ≤ εh_2`` (44)–(45) and ``‖α_r1‖ ≤ ‖ẋ_r1d‖ + ‖K_1‖‖e_r1‖``:
   ``c1 = max κ ε h_2 ‖ẋ_r1d‖``, ``c2 = max κ ε h_2 ‖K_1‖`` over the envelope.
8. **h2 of (44)–(45).** The observer (42)–(43) is ``x̂_r2 = s/(ε²s² + λ̄_1 εs + 1) x_r1``,
   so ``ξ_2 = −ελ̄_1 ẍ_r1 + O(ε²)``: ``h_2 := λ̄_1 max‖ẍ_r1d‖`` (the reference
   acceleration standing in for the closed-loop one); ε is the scenario's
   (:func:`fwmav.scenarios.controller_model.high_gain_epsilon`).
9. **s_i, l_i of (34), (56).** Gaussian basis functions are ≤ 1, so
   ``‖S_i‖ ≤ s_i = √nodes`` and ``l_i = nodes``.
10. **C1 (36), C2 (59) are not computable**: they need ``‖W*_i‖``, ``ε̄`` (and
    ``‖St_i‖`` for C2), which the paper leaves unknown. They are ``None`` in
    :attr:`StabilityReport.bounds`; the computable part is reported as
    ``C1_known = ½β_rᵀβ_r`` and ``C2_known = c1² + ½(‖K_2‖² + Σ_i 2l_i/σ_i)ε²h_2² +
    ½β_rᵀβ_r``, lower bounds of C1, C2.
11. **Ultimate bounds.** By Lemma 1 / (83), ``V(t) ≤ V(0)e^{−ρt} + C/ρ``; ``C0/rho0``
    and ``C3/rho3`` are reported where ρ > 0.
12. **PD (81)** has no stability analysis in the paper: the report has no attitude
    conditions and lists the attitude loop in :attr:`StabilityReport.unchecked`
    (not "pass"). Its position loop (73) is checked as usual.
13. **Position (74)** has sign typos: ``−D̃ᵀ(−K_d M_t⁻¹ − I)D̃`` is read as
    ``−D̃ᵀ(K_d M_t⁻¹ − I)D̃`` as in (75), (77), and ``−ρ3 V̇3`` as ``−ρ3 V3``. With
    ``M_t = m I`` the position conditions and ρ3 are state-independent (no
    worst-case state). ``σ_i/Γ_i⁻¹`` of (35) is ``σ_iγ_i`` for ``Γ_i = γ_i I``, and
    ``σ_i/(2Γ_i⁻¹)`` of (58) is ``σ_iγ_i/2``.
14. **Singular T.** At θ2 = ±90° ``M_r``, ``M_0`` are not invertible; the margins
    there are −∞ (violated).
15. **The scenario's own weights** (docs/paper-notes.md, "Stability conditions for
    the scenario's own weights"). With the laws' ``−P e_1`` (``e1_weight``), ``V``
    has ``½ e_1ᵀ P e_1`` and ``(c/2) D̃ᵀD̃``, and Young's inequality has weights
    ``a``, ``b`` (:mod:`fwmav.analysis.young`): ``K_2 − ½Ṁ_r − (a/2) I``,
    ``K M⁻¹ − (b/2 + 1/(2ac)) I``, ``K_2 − a I`` (37), ``K_2 − (5a/2) I`` and
    ``sym(P K_1) − (c_2²/a) I`` (60), ``K_4 − (a/2) I`` (77); the rates take
    ``2λ_min(sym(P K_1))/λ_max(P)`` and ``C = (c/(2b)) βᵀβ``. ``young=None``: the
    paper's ``a = b = c = 1`` for a loop with ``P = I`` (its printed form), else
    :func:`~fwmav.analysis.young.auto_weights`; a weighted condition fails only if
    no weights satisfy it.
"""
import math

import numpy as np

from . import lyapunov as ly
from .envelope import reference_envelope, sample_count
from .stability_report import Condition, EnvelopeState, StabilityReport
from .young import choose_weights, condition_tag, weights_note
from ..components.registry import component_name, load
from ..errors import ConfigError
from ..scenarios.controller_model import high_gain_epsilon, nominal_inertia
from ..scenarios.model import Scenario, load_scenario
from ..vehicle.model import Vehicle, load_vehicle

EYE = np.eye(3)

__all__ = ["check", "reference_envelope", "sample_count", "Condition", "EnvelopeState",
           "StabilityReport"]


def _worst(loop, equation, name, expression, margins, env, implicit=False, **kw):
    """The condition at its worst sample (NaN counts as −∞)."""
    m = np.where(np.isnan(margins), -np.inf, np.asarray(margins, dtype=float))
    i = int(np.argmin(m))
    return Condition(loop, equation, name, expression, float(m[i]), env.state(i), implicit, **kw)


def _min(values):
    v = np.asarray(values, dtype=float)
    return float(np.min(np.where(np.isnan(v), -np.inf, v)))


def _model_based(sc, veh, env, bad, out, young):
    g = sc.attitude_gains
    p, k = g.get("e1_weight", EYE), g["observer_gain"]
    m, mdot = ly.plant_inertia(veh.inertia, env.angles, env.rates)
    prem = np.where(bad, -np.inf, ly.lambda_min(m))
    sup_d = ly.damping_margin(g["K2"], mdot, 0.0)
    sup_o = np.where(bad, -np.inf, ly.observer_margin(k, ly.safe_inverse(m, bad), 0.0))
    w, form = choose_weights(young, p, _min(sup_d), 1, _min(sup_o))
    damp, obs = sup_d - w.damping_shift(1), sup_o - w.observer_shift
    paper = form == "paper"
    out["conditions"] += [
        _worst("attitude", "(16)", "sym(Mr) > 0", "V0 of (16) is positive definite: smallest "
               "eigenvalue of the symmetric part of Mr = Ip T is positive", prem, env, True,
               **condition_tag(w, form, "")),
        _worst("attitude", "(23)", "K2 - Mr'/2 - I/2 > 0" if paper else "K2 - Mr'/2 - (a/2) I > 0",
               "smallest eigenvalue of the symmetric part of K2 - (1/2) dMr/dt - (a/2) I is "
               "positive", damp, env, **condition_tag(w, form, "a")),
        _worst("attitude", "(23)",
               "K Mr^-1 - I > 0" if paper else "K Mr^-1 - (b/2 + 1/(2ac)) I > 0",
               "smallest eigenvalue of the symmetric part of K Mr^-1 - (b/2 + 1/(2ac)) I is "
               "positive (K: attitude observer gain)", obs, env, **condition_tag(w, form, "abc"))]
    out["rates"]["rho0"] = _min(ly.rho0(ly.e1_rate(p, g["K1"]), damp, m, obs))
    out["bounds"]["C0"] = w.beta_factor * out["beta_rr"]
    out["weights"]["attitude"] = w


def _nn(sc, veh, env, bad, out, psi, output_feedback, young):
    g, net = sc.attitude_gains, sc.network
    k1, k2, k = g["K1"], g["K2"], g["observer_gain"]
    p = g.get("e1_weight", EYE)
    m0 = ly.nominal_inertia_stack(nominal_inertia(sc, veh), env.angles)
    m0_inv = ly.safe_inverse(m0, bad)
    lyap, sub = ("(52)", "2") if output_feedback else ("(31)", "1")
    eq = "(60)" if output_feedback else "(37)"
    terms = 5 if output_feedback else 2
    sup_d = float(ly.lambda_min(k2))
    sup_o = _min(np.where(bad, -np.inf, ly.lambda_min(k @ m0_inv)))
    sup_e1 = float(ly.lambda_min(p @ k1))
    c2 = 0.0
    if output_feedback:
        eps, lam = high_gain_epsilon(sc, veh), sc.hgo_lambda
        acc = np.linalg.norm(env.accelerations, axis=1)
        h2 = lam * float(acc.max())
        kappa = ly.coriolis_gain(nominal_inertia(sc, veh), env.angles)
        c1 = float(np.max(kappa * eps * h2 * np.linalg.norm(env.rates, axis=1)))
        c2 = float(np.max(kappa)) * eps * h2 * float(ly.norm2(k1))
        out["parameters"].update(epsilon=eps, h2=h2, c1=c1, c2=c2)
    w, form = choose_weights(young, p, sup_d, terms, sup_o, **({"e1": sup_e1, "c2": c2}
                                                         if output_feedback else {}))
    paper, shift = form == "paper", w.observer_shift
    conds = [_worst("attitude", lyap, "M0 > 0", f"V{sub} of {lyap} is positive definite: "
                    "smallest eigenvalue of M0 = T' I0 T is positive",
                    np.where(bad, -np.inf, ly.lambda_min(m0)), env, True,
                    **condition_tag(w, form, ""))]
    if psi is None:
        star = ly.psi_threshold(k, m0_inv[~bad], shift) if np.any(~bad) else np.inf
        psi_used = 2.0 * star if np.isfinite(star) and not np.any(bad) else np.inf
        how = (f"auto: 2x the smallest value {star:.4g} for which {eq} holds over the envelope"
               if np.isfinite(psi_used) else f"no finite psi{sub} satisfies {eq} on the envelope; "
               f"margin is its supremum lambda_min(sym(K M0^-1)) - {shift:.4g}")
    else:
        psi_used, how = float(psi), "given"
    obs = np.where(bad, -np.inf, ly.young_observer_margin(k, m0_inv, psi_used, shift))
    damp = sup_d - w.damping_shift(terms)
    out["parameters"][f"psi{sub}"] = psi_used
    out["assumptions"].append(f"psi{sub} = {psi_used:.4g} ({how}); psi{sub} <= 4 (b/2 + 1/(2ac))"
                              f" can never satisfy {eq}; a larger psi{sub} enlarges C{sub}")
    beta = w.beta_factor * out["beta_rr"]
    if output_feedback:
        i = int(np.argmax(kappa))
        e1 = sup_e1 - w.e1_shift(c2)
        conds += [Condition("attitude", eq, "K1 - c2^2 I > 0" if paper else
                            "sym(P K1) - (c2^2/a) I > 0", "smallest eigenvalue of sym(P K1) - "
                            "(c2^2/a) I is positive (c2 bounds C0(xr1, alpha_r1) xi2, (53))",
                            e1, env.state(i), **condition_tag(w, form, "a")),
                  Condition("attitude", eq, "K2 - 5/2 I > 0" if paper else "K2 - (5a/2) I > 0",
                            "smallest eigenvalue of K2 - (5a/2) I is positive", damp,
                            **condition_tag(w, form, "a"))]
        rho = ly.rho2(ly.e1_rate(p, k1, w.e1_shift(c2)), damp, m0, obs, net.sigma, net.gamma)
        l_sum = float(np.sum(2.0 * net.nodes / net.sigma))
        known = (c1 ** 2 / w.a + 0.5 * (float(ly.norm2(k2)) ** 2 / w.a + l_sum) * eps ** 2 * h2 ** 2
                 + beta) if w.feasible else np.inf
        out["assumptions"] += [
            f"epsilon = {eps:.4g} s (high-gain observer), h2 = lambda1 max|xr1d''| = {h2:.4g} "
            f"(xi2 = -epsilon lambda1 xr1'' + O(epsilon^2)), c1 = {c1:.4g}, c2 = {c2:.4g} "
            "(from |C0(q, v) y| <= kappa |v| |y|, max over the envelope)",
            f"|S_i| <= s_i = sqrt(nodes) = {math.sqrt(net.nodes):.4g}, l_i = nodes = {net.nodes}"]
    else:
        conds.append(Condition("attitude", eq, "K2 - I > 0" if paper else "K2 - a I > 0",
                               "smallest eigenvalue of K2 - a I is positive", damp,
                               **condition_tag(w, form, "a")))
        rho = ly.rho1(ly.e1_rate(p, k1), damp, m0, obs, net.sigma, net.gamma)
        known = beta
    extra = "1" if paper else "b/2 + 1/(2ac)"
    conds.append(_worst("attitude", eq, f"K M0^-1 - (|K M0^-1|^2/psi{sub} + {extra}) I > 0",
                        f"smallest eigenvalue of the symmetric part of K M0^-1 - (|K M0^-1|^2/"
                        f"psi{sub} + {extra}) I is positive (K: attitude observer gain)", obs, env,
                        **condition_tag(w, form, "abc", f" psi={psi_used:.3g}")))
    out["conditions"] += conds
    out["rates"][f"rho{sub}"] = _min(np.where(bad, -np.inf, rho))
    out["bounds"][f"C{sub}"] = None
    out["bounds"][f"C{sub}_known"] = known
    out["weights"]["attitude"] = w
    out["assumptions"].append(f"C{sub} needs |W*_i| and the NN error bound eps_bar"
                              + (" and |St_i|" if output_feedback else "")
                              + f" (unknown): not computable; C{sub}_known is its computable "
                              f"part (a lower bound)")


def _position(sc, veh, out, young):
    gp, mass = sc.position_gains, veh.mass
    p, kd = gp.get("e1_weight", EYE), gp["observer_gain"]
    sup_d = float(ly.lambda_min(gp["K4"]))
    sup_o = float(ly.observer_margin(kd, EYE / mass, 0.0))
    w, form = choose_weights(young, p, sup_d, 1, sup_o)
    damp, obs = sup_d - w.damping_shift(1), sup_o - w.observer_shift
    paper = form == "paper"
    out["conditions"] += [
        Condition("position", "(77)", "K4 - I/2 > 0" if paper else "K4 - (a/2) I > 0",
                  "smallest eigenvalue of K4 - (a/2) I is positive", damp,
                  **condition_tag(w, form, "a")),
        Condition("position", "(77)", "Kd Mt^-1 - I > 0" if paper else
                  "Kd Mt^-1 - (b/2 + 1/(2ac)) I > 0", "smallest eigenvalue of Kd Mt^-1 - "
                  "(b/2 + 1/(2ac)) I is positive (Mt = m I, Kd: position observer gain)", obs,
                  **condition_tag(w, form, "abc"))]
    out["rates"]["rho3"] = ly.rho3(ly.e1_rate(p, gp["K3"]), damp, mass, obs)
    beta_t = out["parameters"]["beta_t"]
    out["bounds"]["C3"] = w.beta_factor * float(beta_t @ beta_t)
    out["weights"]["position"] = w
    out["assumptions"].append(
        f"beta_t = |A| omega of the position disturbance = {np.array2string(beta_t, precision=4)}"
        "; position conditions are state-independent (Mt = m I)")


def check(scenario, vehicle=None, *, samples=None, times=None, psi=None,
          young=None):
    """Evaluate the stability conditions of Sec. IV for ``scenario`` on ``vehicle``.

    Parameters
    ----------
    scenario : str, path or Scenario
        Shipped scenario name, TOML path or a loaded :class:`Scenario`.
    vehicle : str, path or Vehicle, optional
        Shipped vehicle name, TOML path or a loaded :class:`Vehicle`; default: the
        scenario's.
    samples : int, optional
        Number of envelope samples over ``[0, duration]`` (default: :func:`sample_count`).
    times : array_like, optional
        Explicit sample times instead (e.g. ``[0.0]``).
    psi : float, optional
        ψ1 (37) or ψ2 (60) of the NN controllers (default: automatic, decision 5).
    young : {None, "paper", "auto"}, optional
        Young weights ``a``, ``b``, ``c`` (decision 15): ``"paper"`` all 1, ``"auto"``
        :func:`fwmav.analysis.young.auto_weights`; default: per loop, the paper's if
        its ``e1_weight`` ``P = I``, else automatic.

    Returns
    -------
    StabilityReport
        Conditions with worst-case margins over the **reference envelope** (78)
        — ``x_r1 = x_r1d(t)``, ``x_r2 = ẋ_r1d(t)`` — not over the closed-loop
        trajectory; worst-case rates ρ; bounds C; the assumptions made.

    Raises
    ------
    fwmav.errors.ConfigError
        Unknown or invalid scenario or vehicle, or invalid ``samples``/``times``/``psi``/
        ``young``.
    """
    sc = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
    veh = vehicle if isinstance(vehicle, Vehicle) else load_vehicle(
        sc.vehicle if vehicle is None else vehicle)
    if (samples is not None and samples < 1) or (times is not None and np.size(times) == 0) \
            or (psi is not None and not psi > 0) or young not in (None, "paper", "auto"):
        raise ConfigError("check: samples must be >= 1, times non-empty, psi positive and "
                          "young one of 'paper', 'auto'")
    env = reference_envelope(sc, samples, times)
    bad = ly.singular_states(env.angles)
    beta_r = np.abs(sc.disturbance[0, :3] * sc.disturbance[1, :3])
    beta_t = np.abs(sc.disturbance[0, 3:] * sc.disturbance[1, 3:])
    out = {"conditions": [], "rates": {}, "bounds": {}, "beta_rr": float(beta_r @ beta_r),
           "weights": {}, "parameters": {"beta_r": beta_r, "beta_t": beta_t},
           "assumptions": [
               "reference envelope: x_r1 = x_r1d(t), x_r2 = x_r1d'(t) of (78); not the closed loop",
               "lambda_min/lambda_max of non-symmetric matrices (Mr = Ip T, dMr/dt, K Mr^-1, "
               "K M0^-1) are those of their symmetric parts; matrix norms are spectral norms",
               "K(e_r2) = the constant attitude observer gain K; K_d = the position observer gain"]}
    unchecked = []
    try:
        with np.errstate(all="ignore"):
            _conditions(sc, veh, env, bad, out, unchecked, psi, young)
    except np.linalg.LinAlgError as exc:
        raise ConfigError(f"the stability conditions of {sc.name} on {veh.name} cannot be "
                          f"evaluated ({exc}): a gain or an inertia beyond double precision?"
                          ) from None
    return StabilityReport(
        scenario=sc.name, vehicle=veh.name, attitude_controller=sc.controller_name,
        conditions=out["conditions"], rates=out["rates"], bounds=out["bounds"],
        assumptions=out["assumptions"], unchecked=unchecked, parameters=out["parameters"],
        samples=int(env.t.size),
        t_range=(float(env.t[0]), float(env.t[-1])),
        position_controller=component_name(sc.position_controller, "position"))


def _component_conditions(sc, veh, out, unchecked):
    """The conditions a user's attitude controller states (``conditions()``), or a note
    that it states none."""
    from ..closed_loop.build import component_context
    component, table = sc.attitude_component, sc.attitude
    context = component_context(sc, veh, "attitude")
    stated = component.conditions(table, context, component.values(table, context))
    if not stated:
        unchecked.append(f"{sc.controller_name}: no conditions (the component states no "
                         f"stability condition; not checked)")
        return
    for name, margin in stated:
        out["conditions"].append(Condition("attitude", component.equation, str(name),
                                           str(name), float(margin), form="component"))


#: The attitude controllers whose conditions the paper states (Sec. IV).
PAPER_CONDITIONS = ("model-based", "nn-full-state", "nn-output-feedback")


def _conditions(sc, veh, env, bad, out, unchecked, psi, young):
    """Fill ``out`` with the conditions, rates and bounds of every loop (:func:`check`)."""
    kind = sc.attitude_controller
    if sc.position_controller != "model-based":
        name = component_name(sc.position_controller, "position")
        if getattr(load(sc.position_controller, "position"), "steers_attitude", False):
            unchecked.append(f"position controller {name} steers the attitude: the attitude "
                             f"reference is its command, not (78), and (77) holds for (73) "
                             f"with a force in every direction (not checked)")
            return
        unchecked.append(f"position controller {name}: (77) holds for the paper's (73) "
                         f"(not checked)")
    if kind == "pd":
        unchecked.append("PD (81): the paper states no stability condition (not checked)")
    elif kind not in PAPER_CONDITIONS:
        _component_conditions(sc, veh, out, unchecked)
    else:
        out["assumptions"].append(
            "beta_r = |A| omega of the attitude disturbance = "
            f"{np.array2string(out['parameters']['beta_r'], precision=4)} "
            "(bound of |dD_r/dt|, used where the paper writes beta_r)")
        if kind == "model-based":
            _model_based(sc, veh, env, bad, out, young)
        else:
            if kind == "nn-full-state":
                out["assumptions"].append("(35) prints lambda_max(Mr); V1 (31) has M0, so "
                                          "lambda_max(M0) is used")
            _nn(sc, veh, env, bad, out, psi, kind == "nn-output-feedback", young)
        if np.any(bad):
            out["assumptions"].append("the reference reaches pitch +-90 deg: T singular there, "
                                      "margins -inf")
    if sc.position_controller == "model-based":
        _position(sc, veh, out, young)
    out["assumptions"] += [weights_note(loop, w, (sc.attitude_gains if loop == "attitude" else
                                                  sc.position_gains).get("e1_weight", EYE))
                           for loop, w in out["weights"].items()]
    for c, r in (("C0", "rho0"), ("C3", "rho3")):
        if c in out["bounds"] and out["rates"][r] > 0 and np.isfinite(out["bounds"][c]):
            out["bounds"][f"{c}/{r}"] = out["bounds"][c] / out["rates"][r]
    out["parameters"].update({f"young_{loop}": w for loop, w in out["weights"].items()})
