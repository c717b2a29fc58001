"""The paper's closed loops linearised at hover have the poles their equations give.

At hover (references held at zero, no disturbance) the attitude loop does not depend on
the position states (the attitude laws read angles and rates only) and the position loop
(73) does not depend on the attitude (it commands R_IB⁻¹ of the force it wants, so R_IB u_t
is that force whatever the attitude): the spectrum is the union of the two loops'.
"""
from pathlib import Path

import numpy as np
import pytest
from numpy.polynomial import polynomial as poly

import fwmav.control as fc
from fwmav.errors import ConfigError
from fwmav.controllers.rbf_network import rbf_basis
from fwmav.scenarios.controller_model import high_gain_epsilon, nominal_inertia
from fwmav.scenarios.model import load_scenario
from fwmav.vehicle.model import load_vehicle

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "custom_controller"
POSITION = ("x", "y", "z", "vx", "vy", "vz")
RTOL = 1e-10        # relative to |pole|; measured: 2e-13 at most


def assert_same_poles(computed, expected, rtol=RTOL):
    """The two multisets of poles match, each within ``rtol · max(|pole|, 1)``."""
    computed, expected = list(np.asarray(computed)), list(np.asarray(expected))
    assert len(computed) == len(expected)
    for pole in expected:
        gaps = np.abs(np.array(computed) - pole)
        nearest = int(np.argmin(gaps))
        assert gaps[nearest] <= rtol * max(abs(pole), 1.0), (pole, computed[nearest])
        computed.pop(nearest)


def blocks(sys):
    """Indices of the attitude states (rigid body and attitude controller) and the
    position states (rigid body and position controller)."""
    names = list(sys.state_labels)
    position = [i for i, n in enumerate(names) if n in POSITION or n.startswith("position.")]
    attitude = [i for i in range(len(names)) if i not in position]
    return attitude, position


def position_poles(scenario, vehicle):
    """(73) with (67)–(69) at hover, per axis: ``ė_1 = e_2 − K_3 e_1``,
    ``m ė_2 = −P_t e_1 − K_4 e_2 + D̃``, ``dD̃/dt = −(K_d/m) D̃``; the roots of
    ``m s² + (K_4 + m K_3) s + K_3 K_4 + P_t`` and ``−K_d/m`` (diagonal gains)."""
    g, m = scenario.position_gains, vehicle.mass
    poles = []
    for i in range(3):
        k3, k4, kd, pt = (g[n][i, i] for n in ("K3", "K4", "observer_gain", "e1_weight"))
        poles += list(np.roots([m, k4 + m * k3, k3 * k4 + pt])) + [-kd / m]
    return poles


def pd_attitude_poles(scenario, vehicle):
    """(81) on (3) at hover (``M_r = I_p``, ``C_r = 0``): the roots of
    ``det(I_p s² + K_d s + K_p)``, the eigenvalues of its companion matrix."""
    inertia, g = vehicle.inertia, scenario.attitude_gains
    inv = np.linalg.inv(inertia)
    return np.linalg.eigvals(np.block([[np.zeros((3, 3)), np.eye(3)],
                                       [-inv @ g["Kp"], -inv @ g["Kd"]]]))


@pytest.mark.parametrize("vehicle_name", ["unit", "hummingbird-robot"])
def test_pd_loop_poles_are_roots_of_i_s2_plus_kd_s_plus_kp_and_of_the_position_loop(
        vehicle_name):
    scenario, vehicle = load_scenario("paper-pd"), load_vehicle(vehicle_name)
    sys = fc.linearize(scenario, vehicle)
    attitude, position = blocks(sys)
    assert len(attitude) == 6 and len(position) == 9
    assert np.all(sys.A[np.ix_(attitude, position)] == 0.0)
    coupling = np.abs(sys.A[np.ix_(position, attitude)]).max()
    assert coupling <= 1e-12 * np.abs(sys.A[np.ix_(position, position)]).max()
    if vehicle_name == "unit":          # I = I_3, diagonal gains: s² + K_d s + K_p per axis
        g = scenario.attitude_gains
        per_axis = np.roots([1.0, g["Kd"][0, 0], g["Kp"][0, 0]])
        np.testing.assert_allclose(np.sort_complex(pd_attitude_poles(scenario, vehicle)),
                                   np.sort_complex(np.tile(per_axis, 3)), rtol=1e-12)
    assert_same_poles(sys.poles(), list(pd_attitude_poles(scenario, vehicle))
                      + position_poles(scenario, vehicle))


def nn_output_feedback_axis_polynomial(m, p, k1, k2, k, lam, eps, gamma, sigma, rho):
    """The characteristic polynomial (ascending coefficients) of one attitude axis of
    (46), (47), (50) with (42)–(43) at hover on a diagonal vehicle with ``I_0 = I_p``.

    With ``N(s) = ε² s² + λ̄_1 ε s + 1``, the high-gain estimate ``x̂_2 = s q / N`` (42)–(43);
    ``ê_2 = x̂_2 + K_1 q`` (the angle error from the measured angle); the network (47)
    acts only along ``S* = S(0)``: its output ``w = S*ᵀŴ`` obeys
    ``ẇ = −Γ(ρ ê_2 + σ w)``, ``ρ = |S*|²`` (its other directions decay at ``−Γσ``);
    the observer (50): ``D̂ = ê_3 + K ê_2``, ``M dê_3/dt = −K v`` with
    ``v = u + D̂ = −P q − K_2 ê_2 + w``; the plant ``M s² q = u = v − D̂``. Then
    ``M² s³ q = (M s + K) v − K M s ê_2``, and, multiplied by ``N (s + Γσ)``, the
    sixth-degree polynomial returned. (The quartic ``M ε² s⁴ + M λ̄_1 ε s³ + M s² + K_2 s
    + K_1 K_2`` of docs/paper-notes.md is what remains of it without ``P``, the observer
    and the network, and with ``K_1 λ̄_1 ε ≪ 1``.)"""
    n = np.array([1.0, lam * eps, eps ** 2])
    s, a = np.array([0.0, 1.0]), np.array([gamma * sigma, 1.0])
    plant = poly.polymul(poly.polymul(a, n), [0, 0, 0, m * m])
    weight = p * poly.polymul(poly.polymul([k, m], a), n)
    gains = poly.polyadd(poly.polymul([k, m], poly.polyadd(k2 * a, [gamma * rho])),
                         poly.polymul([0, k * m], a))
    return poly.polyadd(poly.polyadd(plant, weight),
                        poly.polymul(gains, poly.polyadd(s, k1 * n)))


def test_high_gain_observer_loop_poles_are_the_roots_of_its_sextic_and_the_weight_decay():
    scenario, vehicle = load_scenario("paper-nn-output-feedback"), load_vehicle("unit")
    sys = fc.linearize(scenario, vehicle)
    attitude, position = blocks(sys)
    nodes = scenario.network.nodes
    assert len(attitude) == 6 + 3 + 3 + 3 + 3 * nodes      # body, ê_3, π_1, x̂_2, Ŵ
    assert np.all(sys.A[np.ix_(attitude, position)] == 0.0)
    g, net = scenario.attitude_gains, scenario.network
    s_star = rbf_basis(np.zeros(12), net.centres(), net.width)          # Ẑ = 0 at hover
    coefficients = nn_output_feedback_axis_polynomial(
        vehicle.inertia[0, 0], g["e1_weight"][0, 0], g["K1"][0, 0], g["K2"][0, 0],
        g["observer_gain"][0, 0], scenario.hgo_lambda, high_gain_epsilon(scenario, vehicle),
        net.gamma[0], net.sigma[0], s_star @ s_star)
    assert coefficients.size == 7
    per_axis = list(poly.polyroots(coefficients))
    decay = [-net.gamma[0] * net.sigma[0]] * (3 * (nodes - 1))
    expected = 3 * per_axis + decay
    assert_same_poles(np.linalg.eigvals(sys.A[np.ix_(attitude, attitude)]), expected)
    assert_same_poles(sys.poles(), expected + position_poles(scenario, vehicle))
    assert np.all(sys.poles().real < 0)


def test_user_pd_component_linearises_as_the_built_in_pd():
    vehicle = load_vehicle("unit")
    user = fc.linearize(load_scenario(EXAMPLE / "paper-pd-user.toml"), vehicle)
    built_in = fc.linearize(load_scenario("paper-pd"), vehicle)
    assert user.state_labels == built_in.state_labels
    assert user.input_labels == built_in.input_labels
    for a, b in zip((user.A, user.B, user.C, user.D),
                    (built_in.A, built_in.B, built_in.C, built_in.D)):
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=0.0)


def test_paper_notes_quartic_gives_four_poles_per_axis_within_the_observer_it_leaves_out():
    # On the hummingbird robot K_1 λ̄_1 ε ≈ 1e-6 and P ≪ K_1 K_2: of the sextic's terms the
    # quartic drops the network (a pole near -Γσ) and the observer (50), whose gain is
    # K/K_2 = 5 % of the law's; each root of the quartic is a pole of the loop to that.
    scenario, vehicle = load_scenario("paper-nn-output-feedback"), load_vehicle(
        "hummingbird-robot")
    poles = fc.linearize(scenario, vehicle).poles()
    g, eps, lam = scenario.attitude_gains, high_gain_epsilon(scenario, vehicle), \
        scenario.hgo_lambda
    for i in range(3):
        m = nominal_inertia(scenario, vehicle)[i, i]
        k1, k2, k = g["K1"][i, i], g["K2"][i, i], g["observer_gain"][i, i]
        assert k1 * lam * eps < 1e-5
        for root in np.roots([m * eps ** 2, m * lam * eps, m, k2, k1 * k2]):
            assert np.abs(poles - root).min() <= k / k2 * abs(root)


def test_lqr_example_loop_linearised_at_hover_has_its_design_poles():
    # lqr_hover.py applies its LQR torque through computed torque with Î = I_p: at hover
    # the composed loop's attitude is the design model ë = Î⁻¹ v, closed by the gains it
    # designed with python-control on fwmav.control.linearize_plant.
    from fwmav.closed_loop.build import component_values
    scenario, vehicle = load_scenario(EXAMPLE / "lqr-hover.toml"), load_vehicle(
        "hummingbird-robot")
    gains = {k: np.array(v) for k, v in
             component_values(scenario, vehicle)["attitude"]["parameters"].items()}
    inv, z, i = np.linalg.inv(vehicle.inertia), np.zeros((3, 3)), np.eye(3)
    design = np.linalg.eigvals(np.block([[z, i, z], [z, z, i], [-inv @ gains["Ki"],
                                        -inv @ gains["Kp"], -inv @ gains["Kd"]]]))
    sys = fc.linearize(scenario, vehicle)
    attitude, position = blocks(sys)
    assert len(attitude) == 9
    assert_same_poles(sys.poles(), list(design) + position_poles(scenario, vehicle))


def test_the_beating_wings_are_refused_before_a_search_and_pointed_to_their_average():
    with pytest.raises(ConfigError, match="flapping plant has no operating point.*"
                                          "flapping-averaged"):
        fc.linearize("flapping-hover", at="hover")
    with pytest.raises(ConfigError, match="phase of the wingbeat"):
        fc.trim("flapping-model-based")
    with pytest.raises(ConfigError, match="flapping-motor plant has no operating point"):
        fc.linearize("flapping-motor-hover")
