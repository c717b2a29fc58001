"""Tests of the stability-condition checker against hand-derived values (Sec. IV of the paper)."""
import dataclasses
import math
from types import MappingProxyType

import numpy as np
import pytest

from fwmav.analysis.stability import StabilityReport, check
from fwmav.errors import ConfigError
from fwmav.references import sinusoid
from fwmav.scenarios.model import PAPER_SCENARIOS, REALISTIC_SCENARIOS, load_scenario
from fwmav.vehicle.model import load_vehicle

VEHICLES = ("unit", "hummingbird-robot")
I3 = np.eye(3)


def by_name(report, name):
    (cond,) = [c for c in report.conditions if c.name == name]
    return cond


def with_gain(scenario, loop, name, value):
    """The scenario with one gain of ``loop`` ("attitude"/"position") replaced by ``value * I``."""
    field = f"{loop}_gains"
    gains = dict(getattr(scenario, field))
    gains[name] = value * I3
    return dataclasses.replace(scenario, **{field: MappingProxyType(gains)})


def euler_rate_matrix(q):
    """T(q) of eq. (1), written out independently of the package."""
    s1, c1, s2, c2 = math.sin(q[0]), math.cos(q[0]), math.sin(q[1]), math.cos(q[1])
    return np.array([[1, 0, -s2], [0, c1, c2 * s1], [0, -s1, c2 * c1]])


@pytest.fixture(scope="module")
def reports():
    return {(s, v): check(s, v) for s in PAPER_SCENARIOS for v in VEHICLES}


# --- hand-derived values at t = 0 (attitude 0, rates 0.4 rad/s on every axis) -----------

def test_model_based_unit_at_zero_attitude_matches_hand_values():
    # T(0) = I, Ṫ(0, 0.4·1) has symmetric part with eigenvalues ±0.2, 0:
    # λ_min(K2 − ½Ṁ − ½I) = 500 − ½ − 0.1; K M_r⁻¹ − I = 30 I − I.
    r = check("paper-model-based", "unit", times=[0.0])
    assert by_name(r, "K2 - Mr'/2 - I/2 > 0").margin == pytest.approx(499.4, abs=1e-12)
    assert by_name(r, "K Mr^-1 - I > 0").margin == pytest.approx(29.0, abs=1e-12)
    assert by_name(r, "sym(Mr) > 0").margin == pytest.approx(1.0, abs=1e-12)
    assert r.rates["rho0"] == pytest.approx(58.0)          # min(2·500, 2·499.4/1, 2·29)
    assert r.bounds["C0"] == pytest.approx(150.0)          # ½ βᵀβ, β = 10·1 per axis
    assert r.bounds["C0/rho0"] == pytest.approx(150.0 / 58.0)


def test_model_based_hummingbird_at_zero_attitude_matches_hand_values():
    ip = load_vehicle("hummingbird-robot").inertia
    eig = np.linalg.eigvalsh(ip)
    r = check("paper-model-based", "hummingbird-robot", times=[0.0])
    # M_r(0) = I_p is symmetric; K M_r⁻¹ = 30 I_p⁻¹; Ṁ_r = I_p Ṫ is of order 1e-6.
    assert by_name(r, "sym(Mr) > 0").margin == pytest.approx(eig[0], rel=1e-12)
    assert by_name(r, "K Mr^-1 - I > 0").margin == pytest.approx(30 / eig[-1] - 1, rel=1e-10)
    assert by_name(r, "K2 - Mr'/2 - I/2 > 0").margin == pytest.approx(499.5, abs=1e-5)
    assert r.rates["rho0"] == pytest.approx(1000.0)        # 2 λ_min(K1) is the smallest term


def test_full_state_unit_at_zero_attitude_matches_hand_values():
    # M_0(0) = I: K M_0⁻¹ = 50 I, margin 50 − 50²/ψ − 1 = 24 for ψ = 100.
    r = check("paper-nn-full-state", "unit", times=[0.0], psi=100.0)
    assert by_name(r, "K2 - I > 0").margin == 299.0
    assert by_name(r, "K M0^-1 - (|K M0^-1|^2/psi1 + 1) I > 0").margin == pytest.approx(24.0)
    assert by_name(r, "M0 > 0").margin == pytest.approx(1.0)
    assert r.rates["rho1"] == pytest.approx(2.0)           # σΓ = 0.02·100 limits


def test_output_feedback_unit_at_zero_attitude_matches_hand_values():
    # ẍ_r1d(0) = 0 so h2 = c1 = c2 = 0; K M_0⁻¹ = 20 I: 20 − 400/100 − 1 = 15.
    r = check("paper-nn-output-feedback", "unit", times=[0.0], psi=100.0)
    assert by_name(r, "K1 - c2^2 I > 0").margin == pytest.approx(500.0)
    assert by_name(r, "K2 - 5/2 I > 0").margin == 397.5
    assert by_name(r, "K M0^-1 - (|K M0^-1|^2/psi2 + 1) I > 0").margin == pytest.approx(15.0)
    assert r.rates["rho2"] == pytest.approx(1.0)           # σΓ/2 limits


@pytest.mark.parametrize("scenario, vehicle, kd, k3, k4", [
    ("paper-model-based", "unit", 5.0, 600.0, 600.0),
    ("paper-pd", "hummingbird-robot", 10.0, 500.0, 500.0)])
def test_position_conditions_are_state_independent_hand_values(scenario, vehicle, kd, k3, k4):
    m = load_vehicle(vehicle).mass
    r = check(scenario, vehicle)
    obs, damp = by_name(r, "Kd Mt^-1 - I > 0"), by_name(r, "K4 - I/2 > 0")
    assert obs.margin == pytest.approx(kd / m - 1) and obs.worst is None
    assert damp.margin == pytest.approx(k4 - 0.5) and damp.worst is None
    assert r.rates["rho3"] == pytest.approx(min(2 * k3, 2 * (k4 - 0.5) / m, 2 * (kd / m - 1)))
    assert r.bounds["C3"] == pytest.approx(150.0)


# --- the paper's scenarios on both vehicles ---------------------------------------------

@pytest.mark.parametrize("vehicle", VEHICLES)
@pytest.mark.parametrize("scenario", PAPER_SCENARIOS)
def test_paper_scenarios_satisfy_all_conditions_with_positive_rates(reports, scenario, vehicle):
    r = reports[scenario, vehicle]
    assert isinstance(r, StabilityReport)
    assert r.violated == []
    assert all(c.margin > 0 and c.holds for c in r.conditions)
    assert all(v > 0 for v in r.rates.values())


def test_pd_reports_no_attitude_conditions_not_a_pass(reports):
    for v in VEHICLES:
        r = reports["paper-pd", v]
        assert [c for c in r.conditions if c.loop == "attitude"] == []
        assert set(r.rates) == {"rho3"}
        assert any("(81)" in u and "no stability condition" in u for u in r.unchecked)
        assert "no stability condition" in r.format()


def test_worst_case_over_envelope_is_not_larger_than_margin_at_t0(reports):
    for (s, v), full in reports.items():
        psi = full.parameters.get("psi1", full.parameters.get("psi2"))
        full = check(s, v, psi=psi)
        zero = check(s, v, times=[0.0], psi=psi)
        assert [c.name for c in full.conditions] == [c.name for c in zero.conditions]
        for cf, cz in zip(full.conditions, zero.conditions):
            assert cf.margin <= cz.margin * (1 + 1e-12) + 1e-12, (s, v, cf.name)
        for k in full.rates:
            assert full.rates[k] <= zero.rates[k] * (1 + 1e-12), (s, v, k)


def test_worst_case_state_lies_on_the_reference_and_reproduces_the_margin(reports):
    r = reports["paper-model-based", "unit"]
    sc = load_scenario("paper-model-based")
    cond = by_name(r, "sym(Mr) > 0")
    q, dq, _ = sinusoid(cond.worst.t, sc.reference)
    assert np.allclose(cond.worst.angles, q[:3]) and np.allclose(cond.worst.rates, dq[:3])
    t = euler_rate_matrix(cond.worst.angles)        # unit vehicle: M_r = T
    assert cond.margin == pytest.approx(np.linalg.eigvalsh(0.5 * (t + t.T))[0], rel=1e-12)
    # The margin shrinks away from level flight: the worst case is at the largest angles.
    assert max(abs(a) for a in cond.worst.angles) == pytest.approx(0.2, rel=1e-3)


def test_default_envelope_covers_the_horizon_densely(reports):
    r = reports["paper-model-based", "unit"]
    assert r.samples >= 2001 and r.t_range == (0.0, 20.0)
    assert check("paper-model-based", "unit", samples=11).samples == 11


# --- gains lowered so a condition must fail -----------------------------------------------

def test_model_based_with_k2_below_half_violates_23():
    sc = with_gain(load_scenario("paper-model-based"), "attitude", "K2", 0.4)
    r = check(sc, "unit")
    (bad,) = r.violated
    assert bad.equation == "(23)" and bad.name == "K2 - Mr'/2 - I/2 > 0"
    assert bad.margin <= 0.4 - 0.5 - 0.1 + 1e-12              # its value at t = 0
    assert r.rates["rho0"] < 0
    assert "VIOLATED" in r.format()


def test_model_based_with_small_observer_gain_violates_23():
    sc = with_gain(load_scenario("paper-model-based"), "attitude", "observer_gain", 0.5)
    r = check(sc, "unit", times=[0.0])
    assert [c.name for c in r.violated] == ["K Mr^-1 - I > 0"]
    assert r.violated[0].margin == pytest.approx(-0.5)        # 0.5 T(0)⁻¹ − I


def test_small_position_observer_gain_violates_77():
    sc = with_gain(load_scenario("paper-model-based"), "position", "observer_gain", 0.5)
    r = check(sc, "unit")
    assert [(c.equation, c.name) for c in r.violated] == [("(77)", "Kd Mt^-1 - I > 0")]
    assert r.violated[0].margin == pytest.approx(-0.5)


def test_nn_observer_gain_below_inertia_violates_37_for_every_psi():
    sc = with_gain(load_scenario("paper-nn-full-state"), "attitude", "observer_gain", 0.5)
    r = check(sc, "unit")
    assert r.parameters["psi1"] == math.inf
    (bad,) = r.violated
    assert bad.equation == "(37)" and bad.margin <= 0.5 - 1 + 1e-12   # supremum over ψ


def test_output_feedback_with_k2_below_five_halves_violates_60():
    sc = with_gain(load_scenario("paper-nn-output-feedback"), "attitude", "K2", 2.0)
    # keep ε of the paper scenario ("auto" scales as 1/K2 and would raise c2 as well)
    r = check(dataclasses.replace(sc, hgo_epsilon=5e-4), "unit")
    assert [(c.equation, c.name) for c in r.violated] == [("(60)", "K2 - 5/2 I > 0")]


@pytest.mark.parametrize("scenario", ["paper-nn-full-state", "paper-nn-output-feedback"])
def test_psi_at_most_four_can_never_satisfy_the_nn_observer_condition(scenario):
    r = check(scenario, "hummingbird-robot", psi=4.0)
    assert any(c.name.startswith("K M0^-1") for c in r.violated)


def test_auto_psi_is_twice_the_threshold_at_which_the_margin_vanishes():
    auto = check("paper-nn-full-state", "unit")
    name = "K M0^-1 - (|K M0^-1|^2/psi1 + 1) I > 0"
    at_threshold = check("paper-nn-full-state", "unit", psi=auto.parameters["psi1"] / 2)
    sup = check("paper-nn-full-state", "unit", psi=math.inf)
    assert abs(by_name(at_threshold, name).margin) < 1e-9
    assert by_name(auto, name).margin >= 0.5 * by_name(sup, name).margin - 1e-12


# --- bounds, report, input handling ---------------------------------------------------------

def test_nn_bounds_are_not_computable_but_their_known_parts_are(reports):
    full, out = reports["paper-nn-full-state", "unit"], reports["paper-nn-output-feedback", "unit"]
    assert full.bounds["C1"] is None and full.bounds["C1_known"] == pytest.approx(150.0)
    assert out.bounds["C2"] is None and out.bounds["C2_known"] > 150.0
    assert "not computable" in full.format()


@pytest.mark.parametrize("scenario, equations", [
    ("paper-pd", ["(81)", "(77)", "(75)", "(76)"]),
    ("paper-model-based", ["(16)", "(23)", "(77)", "(21)", "(22)", "(75)"]),
    ("paper-nn-full-state", ["(31)", "(37)", "(77)", "(35)", "(36)", "(75)"]),
    ("paper-nn-output-feedback", ["(52)", "(60)", "(77)", "(58)", "(59)", "(75)"])])
def test_format_names_every_equation_and_one_status_per_condition(reports, scenario, equations):
    r = reports[scenario, "unit"]
    text = r.format()
    for eq in equations:
        assert eq in text
    for c in r.conditions:
        (line,) = [ln for ln in text.splitlines() if f" {c.name} " in ln]
        assert "OK" in line and c.equation in line


def test_singular_pitch_on_the_reference_is_violated_not_an_error():
    sc = load_scenario("paper-nn-full-state")
    ref = sc.reference.copy()
    ref[0, 1] = math.pi / 2                       # pitch reaches 90 deg at t = π/4
    for kind in ("model-based", "nn-full-state"):
        s = sc if kind == "nn-full-state" else load_scenario("paper-model-based")
        r = check(dataclasses.replace(s, reference=ref), "unit", times=[0.0, math.pi / 4])
        assert r.violated and all(c.margin == -math.inf for c in r.violated)


def test_bad_input_raises_config_error():
    with pytest.raises(ConfigError):
        check("no-such-scenario", "unit")
    with pytest.raises(ConfigError):
        check("paper-pd", "no-such-vehicle")


def test_report_is_frozen(reports):
    with pytest.raises(dataclasses.FrozenInstanceError):
        reports["paper-pd", "unit"].rates = {}


# --- the array functions behind the conditions ----------------------------------------------

def test_plant_inertia_derivative_is_the_time_derivative_along_the_reference():
    from fwmav.analysis import lyapunov as ly
    from fwmav.analysis.stability import reference_envelope
    sc, ip = load_scenario("paper-model-based"), load_vehicle("hummingbird-robot").inertia
    h, t = 1e-6, np.array([0.3, 1.7, 4.1])
    env, lo, hi = (reference_envelope(sc, times=t + d) for d in (0.0, -h, h))
    _, mdot = ly.plant_inertia(ip, env.angles, env.rates)
    fd = (ly.plant_inertia(ip, hi.angles, hi.rates)[0]
          - ly.plant_inertia(ip, lo.angles, lo.rates)[0]) / (2 * h)
    assert np.allclose(mdot, fd, rtol=1e-6, atol=1e-9 * np.abs(ip).max())


def test_coriolis_gain_bounds_the_bilinear_nominal_coriolis_term():
    from fwmav.analysis import lyapunov as ly
    from fwmav.controllers.nominal import nominal_coriolis_matrix
    rng = np.random.default_rng(1)
    i0 = np.diag([1.0, 2.0, 3.0])
    q = rng.uniform(-0.5, 0.5, (5, 3))
    kappa = ly.coriolis_gain(i0, q)
    for qk, kk in zip(q, kappa):
        for _ in range(20):
            v, y = rng.normal(size=3), rng.normal(size=3)
            lhs = np.linalg.norm(nominal_coriolis_matrix(i0, qk, v) @ y)
            assert lhs <= kk * np.linalg.norm(v) * np.linalg.norm(y) * (1 + 1e-12)


@pytest.mark.parametrize("kwargs", [dict(samples=0), dict(times=[]), dict(psi=0.0),
                                    dict(psi=-1.0), dict(young="unit")])
def test_invalid_sampling_or_psi_raises_config_error(kwargs):
    with pytest.raises(ConfigError):
        check("paper-nn-full-state", "unit", **kwargs)


# --- the conditions for the scenario's own weight P and free Young weights ------------------

def test_paper_scenarios_use_the_paper_form_with_unit_young_weights(reports):
    for (s, v), r in reports.items():
        forced = check(s, v, young="paper")
        assert [(c.name, c.margin) for c in forced.conditions] == \
            [(c.name, c.margin) for c in r.conditions]
        assert forced.rates == r.rates and forced.bounds == r.bounds
        assert all(c.form == "paper" for c in r.conditions)
        assert all(c.weights in ("", "a=b=c=1") or c.weights.startswith("a=b=c=1 psi=")
                   for c in r.conditions)


def test_unit_young_weights_on_a_weighted_scenario_give_the_paper_numbers():
    # realistic-model-based with a = b = c = 1: K4 - a/2 = 0.15 - 0.5, as the paper's (77) reads.
    r = check("realistic-model-based", times=[0.0], young="paper")
    assert by_name(r, "K4 - (a/2) I > 0").margin == pytest.approx(0.15 - 0.5)
    assert by_name(r, "K2 - Mr'/2 - (a/2) I > 0").margin < 0
    assert r.bounds["C3"] == pytest.approx(0.5 * 3 * 0.005 ** 2)


@pytest.mark.parametrize("scenario", REALISTIC_SCENARIOS)
def test_shipped_realistic_scenarios_satisfy_their_own_weighted_conditions(scenario):
    r = check(scenario, "hummingbird-robot")
    assert r.violated == []
    assert all(c.form == "weighted" for c in r.conditions)
    assert all(v > 0 for v in r.rates.values())
    assert all(w.rule == "auto" for k, w in r.parameters.items() if k.startswith("young_"))
    assert "VIOLATED" not in r.format() and "Young weights" in r.format()


def test_auto_weights_keep_half_of_each_supremum():
    # a = λ_min(K2 - Ṁ/2) at its worst sample, b = λ_min(K Mr^-1)/2 = 1/(ac):
    # the damping margin is a/2, the observer margin b (each half its supremum).
    r = check("realistic-model-based")
    w = r.parameters["young_attitude"]
    assert by_name(r, "K2 - Mr'/2 - (a/2) I > 0").margin == pytest.approx(w.a / 2, rel=1e-9)
    assert by_name(r, "K Mr^-1 - (b/2 + 1/(2ac)) I > 0").margin == pytest.approx(w.b, rel=1e-9)
    assert 1.0 / (w.a * w.c) == pytest.approx(w.b)
    wt = r.parameters["young_position"]
    assert wt.a == pytest.approx(0.15)                      # λ_min(K4)
    assert by_name(r, "K4 - (a/2) I > 0").margin == pytest.approx(0.075)
    assert r.rates["rho3"] == pytest.approx(6.0)            # 2 λ_min(P K3)/λ_max(P) = 2·3
    assert r.bounds["C3"] == pytest.approx(wt.c / (2 * wt.b) * 3 * 0.005 ** 2)


def linearised_error_loop(m, p, k1, k2, k_obs):
    """Jacobian of (e1, e2, D̃) at T = I: ė1 = e2 − K1 e1, M ė2 = −P e1 − K2 e2 − D̃,
    dD̃/dt = −K M⁻¹ D̃ (Ḋ = 0): (8), (9) with (18) or (66) with (73), (15)/(70)."""
    mi, z = np.linalg.inv(m), np.zeros((3, 3))
    return np.block([[-k1, I3, z], [-mi @ p, -mi @ k2, -mi], [z, z, -k_obs @ mi]])


@pytest.mark.parametrize("loop, gain, value, name", [
    ("attitude", "K2", -1e-4, "K2 - Mr'/2 - (a/2) I > 0"),
    ("attitude", "observer_gain", -1e-5, "K Mr^-1 - (b/2 + 1/(2ac)) I > 0"),
    ("position", "K4", -0.5, "K4 - (a/2) I > 0"),
    ("position", "observer_gain", -0.1, "Kd Mt^-1 - (b/2 + 1/(2ac)) I > 0")])
def test_weighted_conditions_still_catch_a_genuinely_unstable_loop(loop, gain, value, name):
    sc = with_gain(load_scenario("realistic-model-based"), loop, gain, value)
    veh = load_vehicle("hummingbird-robot")
    g = getattr(sc, f"{loop}_gains")
    m = veh.inertia if loop == "attitude" else veh.mass * I3
    k1 = g["K1"] if loop == "attitude" else g["K3"]
    k2 = g["K2"] if loop == "attitude" else g["K4"]
    jac = linearised_error_loop(m, g["e1_weight"], k1, k2, g["observer_gain"])
    assert np.linalg.eigvals(jac).real.max() > 0            # the loop itself is unstable
    r = check(sc, veh)
    assert name in [c.name for c in r.violated]
    assert r.parameters[f"young_{loop}"].rule == "none"
    assert "VIOLATED" in r.format()


def test_output_feedback_e1_condition_fails_only_when_no_young_weight_works():
    sc = load_scenario("realistic-nn-output-feedback")
    r = check(sc)
    c2, w = r.parameters["c2"], r.parameters["young_attitude"]
    e1 = by_name(r, "sym(P K1) - (c2^2/a) I > 0")
    # feasible a exists iff c2²/λ_min(PK1) < 2 λ_min(K2)/5; the P of the scenario is far inside
    assert e1.margin > 0 and c2 ** 2 / w.a < e1.margin
    weak = with_gain(sc, "attitude", "e1_weight", 1e-14)   # c2²/λ_min(P K1) >> 2 λ_min(K2)/5
    assert "sym(P K1) - (c2^2/a) I > 0" in [c.name for c in check(weak).violated]


def _closed_loop_lyapunov(report, sc, veh, loop, n=400, seed=0):
    """V and V̇ from the closed-loop error equations at random errors, on envelope states.

    Attitude (18): ė1 = e2 − K1 e1 (8), M_r ė2 = −P e1 − K2 e2 − D̃ (9), dD̃/dt = −K M_r⁻¹ D̃ − Ḋ
    (15), V̇ as in (17) (e2ᵀ M_r ė2 + ½ e2ᵀ Ṁ_r e2). Position (73): the same with M_t = m I
    (66), (70), exact. Ḋ is random with |Ḋ_i| ≤ β_i, half of the draws at a corner.
    """
    from fwmav.analysis import lyapunov as ly
    from fwmav.analysis.stability import reference_envelope
    rng = np.random.default_rng(seed)
    g = getattr(sc, f"{loop}_gains")
    w = report.parameters[f"young_{loop}"]
    p, k = g["e1_weight"], g["observer_gain"]
    if loop == "attitude":
        k1, k2, beta = g["K1"], g["K2"], report.parameters["beta_r"]
        env = reference_envelope(sc, times=rng.uniform(0, sc.duration, n))
        m, mdot = ly.plant_inertia(veh.inertia, env.angles, env.rates)
    else:
        k1, k2, beta = g["K3"], g["K4"], report.parameters["beta_t"]
        m, mdot = np.broadcast_to(veh.mass * I3, (n, 3, 3)), np.zeros((n, 3, 3))
    # each part of V of order one times a random scale 1e-12 ... 1e4 (C matters at the small end)
    e1, e2, dt = (rng.normal(size=(n, 3)) * 10.0 ** rng.uniform(-6, 2, (n, 1)) / s ** 0.5
                  for s in (ly.lambda_max(p), ly.lambda_max(m)[:, None], w.c))
    dd = rng.uniform(-1, 1, (n, 3)) * beta
    dd[: n // 2] = -np.sign(dt[: n // 2]) * beta
    mv = lambda a, x: np.einsum("nij,nj->ni", np.broadcast_to(a, (n, 3, 3)), x)  # noqa: E731
    dot = lambda x, y: np.sum(x * y, axis=1)  # noqa: E731
    m_de2 = -mv(p, e1) - mv(k2, e2) - dt
    de1, d_dt = e2 - mv(k1, e1), -mv(k @ np.linalg.inv(m), dt) - dd
    v = 0.5 * dot(e1, mv(p, e1)) + 0.5 * dot(e2, mv(m, e2)) + 0.5 * w.c * dot(dt, dt)
    vdot = dot(e1, mv(p, de1)) + 0.5 * dot(e2, mv(mdot, e2)) + dot(e2, m_de2) + w.c * dot(dt, d_dt)
    return v, vdot


@pytest.mark.parametrize("scenario, vehicle, loop", [
    ("realistic-model-based", "hummingbird-robot", "attitude"),
    ("realistic-model-based", "hummingbird-robot", "position"),
    ("paper-model-based", "unit", "attitude"),
    ("paper-nn-full-state", "hummingbird-robot", "position")])
def test_lyapunov_derivative_is_below_the_reported_bound(scenario, vehicle, loop):
    sc, veh = load_scenario(scenario), load_vehicle(vehicle)
    r = check(sc, veh)
    rho, c = (r.rates["rho0"], r.bounds["C0"]) if loop == "attitude" else \
        (r.rates["rho3"], r.bounds["C3"])
    v, vdot = _closed_loop_lyapunov(r, sc, veh, loop)
    assert rho > 0 and np.all(v > 0)
    assert np.all(vdot <= -rho * v + c + 1e-12 * np.abs(vdot))
    # not vacuous: the slowest draws decay at less than twice the reported rate, and near the
    # reference some draws need C (V̇ > −ρV)
    assert np.any(vdot > -2.0 * rho * v) and np.any(vdot > -rho * v)


def test_gains_beyond_double_precision_are_one_config_error_not_a_linalg_traceback():
    from fwmav.errors import ConfigError
    from fwmav.scenarios.model import load_scenario
    with pytest.raises(ConfigError, match="cannot be evaluated .*beyond double precision"):
        check(load_scenario("paper-model-based", {"attitude.K1": 1e308}), "hummingbird-robot")
