"""Position control through the thrust direction: the paper's (73) for a vehicle whose
thrust is along its body axis only (docs/paper-notes.md, "Flapping plant").

A flapping-wing vehicle makes force along ``−z_B`` only. The paper's position law (73)
asks for the inertial force

    F = −P_t e_t1 − K_4 e_t2 − D̂_t + G_t + M_t α̇_t1                      (73, before R⁻¹)

which the standard cascade realises by thrust and tilt:

- **thrust** ``T = −F · z_B`` (the part of ``F`` along the present thrust axis), applied as
  the body force ``u_t = (0, 0, −T)``;
- **attitude command**: the body axis ``z_B`` along ``−F/|F|`` with the reference's yaw ψ_d
  (78). In the yaw frame, ``a = R_z(−ψ_d)(−F/|F|) = (cφ sθ, −sφ, cφ cθ)``, so
  ``φ_c = atan2(−a_y, √(a_x² + a_z²))`` and ``θ_c = atan2(a_x, a_z)``, each within
  ``±tilt_limit``;
- **reference rates**: the backstepping attitude laws need ``q̇_d`` and ``q̈_d``. Rather than
  differentiate (73) twice (it holds the observer and the measured velocity), ``φ_c, θ_c``
  pass a second-order command filter, ``q̈_f = ω_f² (q_c − q_f) − 2 ζ ω_f q̇_f``, whose
  states give the reference's value, rate and acceleration exactly (command-filtered
  backstepping); yaw keeps (78) and its derivatives.

The observer (67)–(69) is the paper's, driven by the force actually commanded,
``R_IB u_t``. The filter's and the observer's states are the controller's, integrated
with it (advanced by forward Euler in a sampled-data loop).
"""
import numpy as np
from pydantic import Field

from ..components import Param, PositionController, State, compiled
from ..linalg3 import load3, mv, rows, store3
from ..observers.disturbance import observer_start
from ..schema import scenario as _schema
from ..vehicle.kinematics import rotation_inertial_from_body_t
from .position import ModelBasedPosition, position_force_t, position_observer_rate_t


class ThrustVectorTable(_schema.Position):
    """``[position]`` of the thrust-vector cascade: the gains of (73) and its observer, and
    the command filter of the attitude it commands."""
    filter_frequency: float = Field(10.0, gt=0, description="rad/s, ω_f of the command "
                                                            "filter")
    filter_damping: float = Field(1.0, gt=0, description="ζ of the command filter")
    tilt_limit: float = Field(0.5, gt=0, lt=1.5, description="rad, the largest roll and pitch "
                                                             "commanded")


@compiled
def _tilt_command(force, yaw, limit):
    """Roll and pitch that put ``z_B`` along ``−force`` at the yaw ``yaw``, within ``limit``."""
    n = np.sqrt(force[0] ** 2 + force[1] ** 2 + force[2] ** 2)
    bx, by, bz = -force[0] / n, -force[1] / n, -force[2] / n
    c, s = np.cos(yaw), np.sin(yaw)
    ax, ay = c * bx + s * by, -s * bx + c * by
    roll = np.arctan2(-ay, np.sqrt(ax * ax + bz * bz))
    pitch = np.arctan2(ax, bz)
    return min(max(roll, -limit), limit), min(max(pitch, -limit), limit)


@compiled
def thrust_vector_update(t, y, trig, ref, attitude_ref, observer, observer_rate, tilt,
                         tilt_rate, tilt_speed, tilt_speed_rate, mass, gravity, K3, K4,
                         observer_gain, e1_weight, command_filter):
    """Thrust along ``−z_B`` from (73), the commanded attitude through the command filter."""
    xd, dxd, ddxd = ref
    k_obs = rows(observer_gain)
    wanted, d_hat, dalpha, g_t = position_force_t(
        load3(y, 6), load3(y, 9), xd, dxd, ddxd, load3(observer), mass, gravity, rows(K3),
        rows(K4), k_obs, rows(e1_weight))                                         # (67), (73)
    r = rotation_inertial_from_body_t(trig)
    thrust = -(wanted[0] * r[0][2] + wanted[1] * r[1][2] + wanted[2] * r[2][2])
    force = (0.0, 0.0, -thrust)
    store3(observer_rate, position_observer_rate_t(k_obs, mass, mv(r, force), g_t, d_hat,
                                                   dalpha))                       # (69)
    yaw, dyaw, ddyaw = attitude_ref[0][2], attitude_ref[1][2], attitude_ref[2][2]
    w, zeta = command_filter[0], command_filter[1]
    roll_c, pitch_c = _tilt_command(wanted, yaw, command_filter[2])
    acc_roll = w * w * (roll_c - tilt[0]) - 2.0 * zeta * w * tilt_speed[0]
    acc_pitch = w * w * (pitch_c - tilt[1]) - 2.0 * zeta * w * tilt_speed[1]
    tilt_rate[0], tilt_rate[1] = tilt_speed[0], tilt_speed[1]
    tilt_speed_rate[0], tilt_speed_rate[1] = acc_roll, acc_pitch
    attitude = ((tilt[0], tilt[1], yaw), (tilt_speed[0], tilt_speed[1], dyaw),
                (acc_roll, acc_pitch, ddyaw))
    return force, d_hat, attitude


class ThrustVector(PositionController):
    """(73) realised by thrust and tilt, with its observer (67)-(69) and a command filter."""
    name = "thrust-vector"
    equation = "(73)"
    steers_attitude = True
    Table = ThrustVectorTable
    states = {**ModelBasedPosition.states,
              "tilt": State(2, "roll and pitch of the command filter", "rad"),
              "tilt_speed": State(2, "their rates", "rad/s")}
    parameters = {**ModelBasedPosition.parameters,
                  "command_filter": Param(3, "ω_f (rad/s), ζ, tilt limit (rad)")}
    update = thrust_vector_update

    @classmethod
    def values(cls, table, context):
        values = ModelBasedPosition.values(table, context)
        values["command_filter"] = [table.filter_frequency, table.filter_damping,
                                    table.tilt_limit]
        return values

    @classmethod
    def initial(cls, table, context, values):
        # The observer starts from D̂_t(0) = 0 (67); the filter at the initial attitude.
        y0, ref = context.y0, context.reference0
        return {"observer": observer_start(values["observer_gain"], values["K3"], y0[6:9],
                                           y0[9:12], *ref),
                "tilt": y0[0:2], "tilt_speed": y0[3:5]}
