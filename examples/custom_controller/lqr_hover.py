"""LQR attitude control with integral action, designed at hover, applied through computed torque.

Not in He et al. (2017): the gains are not given but computed, by an LQR on the hover
linearisation of the attitude dynamics, and the disturbance is rejected by integral action,
not by the paper's observer (12)-(13).

Plant, eq. (3) with (1):   M_r(q) q̈ + C_r(q, q̇) q̇ = u + D,   M_r = I_p T,  C_r = I_p Ṫ + L.
At hover (q = 0, q̇ = 0: T = I, C_r = 0) it is  I_p q̈ = u + D.

Design model, with the errors of (6) e = q − q_d, ė = q̇ − q̇_d and ξ = ∫ e dt:

    d/dt (ξ, e, ė) = A (ξ, e, ė) + B v,   A = [[0, I, 0], [0, 0, I], [0, 0, 0]],  B = [0; 0; Î⁻¹]

    J = ∫ (ξᵀ Q_ξ ξ + eᵀ Q_e e + ėᵀ Q_ė ė + vᵀ R v) dt

    Aᵀ P + P A − P B R⁻¹ Bᵀ P + Q = 0,     [K_i  K_p  K_d] = R⁻¹ Bᵀ P     (9 × 9 ARE, 3 × 9 gain)

designed with python-control (docs/control.md): the block of (q, q̇) and the torques of
fwmav.control.linearize_plant of the vehicle with the controller's inertia, then
control.lqr(A, B, Q, R, integral_action=[I 0]), which adds ξ̇ = e.

The law: the LQR torque v, applied through the model so that the design model holds at
every attitude, not only at hover (computed torque, with the feedforward of q̈_d):

    v = −τ_I − K_p e − K_d ė,               τ̇_I = K_i e          (τ_I = K_i ξ, N m)
    u = M̂_r(q) (q̈_d + Î⁻¹ v) + Ĉ_r(q, q̇) q̇                    (M̂_r = Î T, Ĉ_r = Î Ṫ + L̂ as (1))

With Î = I_p the closed loop is  ë = Î⁻¹ v + M_r⁻¹ D : the design model, the disturbance
entering through M_r⁻¹. At equilibrium the integral channel cancels D, so the controller
reports  D̂ = M̂_r Î⁻¹ τ_I  as its disturbance estimate.

What comes from where: Î is the controllers' model of the vehicle's inertia (the vehicle
file, changed by the scenario's [model_error]); Q_ξ, Q_e, Q_ė, R from the scenario table.
The state is the integral torque τ_I, of the size of D (~10 N m), not ξ (~1e-12 rad s); its
absolute tolerance is rtol N m (atol = 1.0 per unit of rtol): an error δ in τ_I moves the
attitude by about δ/K_p, 1e-16 rad at rtol 1e-9, while fwmav's default, 1e-3 rtol N m,
collapses the step where τ_I crosses zero (21 times the steps at rtol 1e-9).

With Q_e = Q_ė = 0 and a diagonal Î the design is per axis a third-order Butterworth pattern:
poles ω_c (−1, −½ ± j√3/2), ω_c = (K_i/Î_ii)^⅓, K_i = (Q_ξ/R)^½, K_p = 2 Î_ii ω_c², K_d = 2 Î_ii ω_c.

    [attitude]
    controller = "lqr_hover.py:LQRHover"
    Q_integral = 2.5e23   # 1/(rad s)^2, Q_xi
    Q_angle = 0.0         # 1/rad^2,     Q_e
    Q_rate = 0.0          # s^2/rad^2,   Q_edot
    R = 0.01              # 1/(N m)^2
"""
import numpy as np
from pydantic import Field

from fwmav.components import AttitudeController, Param, State, compiled
from fwmav.errors import ConfigError
from fwmav.linalg3 import add, load3, mm, mv, neg, rows, store3, sub
from fwmav.schema import PositiveVector, Table, vector
from fwmav.schema.base import NonNegativeVector
from fwmav.vehicle.attitude import coriolis_matrix_t
from fwmav.vehicle.kinematics import euler_rate_matrix_dot_t, euler_rate_matrix_t


class Weights(Table):
    """The keys of ``[attitude]``: diagonal LQR weights per axis (roll, pitch, yaw).

    Bryson's rule: a weight is 1/(largest acceptable value)², e.g. R = 1/(10 N m)²."""
    Q_integral: PositiveVector = Field(description="1/(rad s)^2, weight Q_xi of the integral "
                                                   "of the angle error")
    Q_angle: NonNegativeVector = Field(0.0, description="1/rad^2, weight Q_e of the angle "
                                                        "error")
    Q_rate: NonNegativeVector = Field(0.0, description="s^2/rad^2, weight Q_edot of the "
                                                       "rate error")
    R: PositiveVector = Field(description="1/(N m)^2, weight R of the torque")


ANGLES, RATES = ("roll", "pitch", "yaw"), ("roll_rate", "pitch_rate", "yaw_rate")


def hover_attitude_model(vehicle, inertia):
    """``(A, B)`` of the attitude at hover, states ``(q, q̇)``, inputs the torques: the
    block of ``fwmav.control.linearize_plant`` of ``vehicle`` with the inertia ``inertia``
    (the controller's model). Its rows do not depend on the other states (refused if they
    do: the design model would not be the plant's)."""
    from dataclasses import replace

    import fwmav.control as fc
    plant = fc.linearize_plant(replace(vehicle, inertia=np.asarray(inertia, float)))
    x = [plant.state_labels.index(n) for n in ANGLES + RATES]
    u = [plant.input_labels.index(f"u_{a}") for a in ANGLES]
    others = np.delete(plant.A[x], x, axis=1)
    if np.any(others != 0.0):
        raise ConfigError("LQRHover: the attitude at hover depends on other states")
    return plant.A[np.ix_(x, x)], plant.B[np.ix_(x, u)]


def lqr_gains(a, b, q_integral, q_angle, q_rate, r):
    """``(K_i, K_p, K_d)``, each 3×3: ``control.lqr`` of the model ``ẋ = A x + B v``,
    ``x = (e, ė)``, with integral action on the angle error (``ξ̇ = e``); the weights are
    diagonals (3 each)."""
    import control
    angle = np.hstack([np.eye(3), np.zeros((3, 3))])
    q = np.diag(np.concatenate([q_angle, q_rate, q_integral]))      # (e, ė, ξ)
    rm = np.diag(r)
    k, p, poles = control.lqr(a, b, q, rm, integral_action=angle)
    aa = np.block([[a, np.zeros((6, 3))], [angle, np.zeros((3, 3))]])
    bb = np.vstack([b, np.zeros((3, 3))])
    residual = aa.T @ p + p @ aa - p @ bb @ np.linalg.solve(rm, bb.T @ p) + q
    if not (np.all(poles.real < 0) and np.abs(residual).max() <= 1e-6 * np.abs(q).max()):
        raise ConfigError(f"LQRHover: the Riccati solution is not accurate or not stabilising "
                          f"(closed-loop poles {np.sort_complex(poles)})")
    return k[:, 6:9], k[:, 0:3], k[:, 3:6]


def closed_loop_poles(inertia, ki, kp, kd):
    """Eigenvalues (1/s) of the design model closed by ``v = −K_i ξ − K_p e − K_d ė``."""
    z, i, m = np.zeros((3, 3)), np.eye(3), np.linalg.inv(inertia)
    return np.linalg.eigvals(np.block([[z, i, z], [z, z, i], [-m @ ki, -m @ kp, -m @ kd]]))


@compiled
def update(t, y, trig, ref, integral, integral_rate, inertia, inertia_inv, Ki, Kp, Kd):
    """The torque ``u`` and ``D̂`` of the module docstring; writes ``τ̇_I = K_i e``."""
    q, dq = load3(y, 0), load3(y, 3)
    qd, dqd, ddqd = ref
    e, de = sub(q, qd), sub(dq, dqd)
    tau_i = load3(integral)
    inertia_t, inv_t = rows(inertia), rows(inertia_inv)
    v = neg(add(add(tau_i, mv(rows(Kp), e)), mv(rows(Kd), de)))
    t_mat = euler_rate_matrix_t(trig)
    m = mm(inertia_t, t_mat)                                                  # M̂_r = Î T
    c = coriolis_matrix_t(inertia_t, t_mat, euler_rate_matrix_dot_t(trig, dq), dq)
    torque = add(mv(m, add(ddqd, mv(inv_t, v))), mv(c, dq))
    store3(integral_rate, mv(rows(Ki), e))
    return torque, mv(m, mv(inv_t, tau_i))


class LQRHover(AttitudeController):
    """LQR with integral action at hover, through computed torque (module docstring)."""
    name = "lqr-hover"
    description = "LQR with integral action designed at hover, applied by computed torque"
    Table = Weights
    states = {"integral": State(3, "integral torque τ_I = K_i ∫e dt", "N m", atol=1.0)}
    parameters = {"inertia": Param((3, 3), "the controller's model Î of I_p", "kg m^2"),
                  "inertia_inv": Param((3, 3), "Î⁻¹", "1/(kg m^2)"),
                  "Ki": Param((3, 3), "integral gain", "N m/(rad s)"),
                  "Kp": Param((3, 3), "proportional gain", "N m/rad"),
                  "Kd": Param((3, 3), "derivative gain", "N m s/rad")}
    update = update

    @classmethod
    def conditions(cls, table, context, values):
        """For ``fwmav check``: the design model's closed-loop poles are stable, and the
        margin is the distance of the slowest one from the imaginary axis (1/s)."""
        poles = closed_loop_poles(values["inertia"], values["Ki"], values["Kp"], values["Kd"])
        return [("design-model poles in the left half-plane (-max Re, 1/s)",
                 -float(np.max(poles.real)))]

    @classmethod
    def values(cls, table, context):
        from fwmav.scenarios.controller_model import controller_inertia
        inertia = controller_inertia(context.scenario, context.vehicle)
        a, b = hover_attitude_model(context.vehicle, inertia)
        ki, kp, kd = lqr_gains(a, b, vector(table.Q_integral), vector(table.Q_angle),
                               vector(table.Q_rate), vector(table.R))
        return {"inertia": inertia, "inertia_inv": np.linalg.inv(inertia),
                "Ki": ki, "Kp": kp, "Kd": kd}
