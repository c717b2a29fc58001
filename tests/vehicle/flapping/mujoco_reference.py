"""An independent reference for the free flight in vacuum of a flapping-wing vehicle: the
vehicle's ten-degree-of-freedom tree (torso, and per wing a spar on the stroke hinge and a
membrane on the rotation hinge) built in MuJoCo, integrated here by the classical
Runge–Kutta method (a test helper; it shares no code with fwmav's equations of motion).

Frames are fwmav's (:mod:`fwmav.vehicle.flapping.frames`): body x forward, y right, z down;
the MuJoCo world is the inertial north-east-down frame (gravity 0, contacts off). The torso's
frame has its origin at the reference point O, fixed in the torso (fwmav's
``centre_of_mass``: the vehicle's centre of mass with the wings at zero angles), and fwmav's
body axes. Side s = −1 left, +1 right;
wings are indexed 0 (left) and 1 (right). At zero angles each wing's bodies have the torso's
axes, so the MuJoCo joint angles are fwmav's angles:

    stroke   hinge at the wing's hinge, axis −s e_z           angle φ
    rotation hinge at the same point, axis s e_span = e_y'    angle ψ     (R1)

(e_y' the spar body's y axis: s e_span = (0, s², 0) there). A part's local axes [span, chord,
normal] at zero angles are A = [(0, s, 0) (0, 0, 1) (1, 0, 0)] (columns) in its body frame,
left-handed on the left wing (the mirror image), so its centre is A c and its inertia
A I Aᵀ (R2).

MuJoCo's free joint: qpos (position of O, world; quaternion body to world), qvel (velocity
of O, world; angular velocity, body frame). Its equations M(q) q̈ + c(q, q̇) = τ give

    prescribed wings:  M_bb a_b = −c_b − M_bj q̈_j                                (R3)
    free wings:        q̈ = M⁻¹ (τ − c)                                            (R4)

where b are the six base rows and j the four wing joints. Both are integrated by classical
RK4 with the quaternion carried as a vector of R⁴, q̇ = ½ q ⊗ (0, ω) (the exact flow keeps
|q| = 1; MuJoCo reads q/|q| and each step ends normalised), on a grid with every stroke
reversal of either wing on a step boundary (a whole number of steps per part of the
wingbeat; φ̈ jumps there in a split cycle, and the drive voltage has a kink). With motors,
the stops' law (continuous, its slope not) is located: a step ends where a wing reaches a
switch, its branch frozen within the step; and the steps are refined, by a factor that does
not depend on the steps a wingbeat, where the stops' spring and damping or the friction's
tanh are fast (:func:`motor_flight`). RK4 then keeps its fourth order throughout.

The system's centre of mass, linear momentum and angular momentum about the centre of mass
come from MuJoCo's own subtree quantities (``mj_subtreeVel``), not from (R3): in vacuum they
are conserved, which checks the reference.
"""
import math
import time
from dataclasses import dataclass, field

import mujoco
import numpy as np
from fwmav.vehicle.flapping.dynamics import D_LEFT, D_RIGHT, D_FREQUENCY, D_START, drive_voltage
from fwmav.vehicle.flapping.kinematics import wing_angles
from fwmav.vehicle.flapping.layout import (C_FREQUENCY, C_LEFT, C_RIGHT, C_START, W_AMPLITUDE,
                                           W_BIAS, W_FRACTION, W_PHASE, W_PITCH, W_SHARPNESS)

#: ε of the Coulomb friction's tanh(φ̇/ε), rad/s; d_0 of the stops' damping ramp, rad.
FRICTION_RATE = 0.5
STOP_DEPTH = 0.01
#: The friction's tanh turns over in ~2ε/|φ̈| (5 µs at reversal): within |φ̇| <
#: FRICTION_WINDOW ε (beyond it its derivatives are below e^-30 of their peak) the motor
#: flight's steps are refined.
FRICTION_WINDOW = 15.0
FRICTION_TAPER = 0.4
#: The motor flight's step is cut into m = ⌈rate / (RESOLVED_WINGBEATS 2π f)⌉ substeps
#: where the stops or the friction are faster than that (:func:`_stiff_rate`): m does not
#: depend on the steps a wingbeat, so doubling them halves every step.
RESOLVED_WINGBEATS = 8.0
#: Left limit at a reversal: τ (1 − LEFT) is below the break by ~45 ulps (φ̈ changes there
#: by the jerk times ~1e-16 s, at rounding).
LEFT = 1e-14
#: The smallest principal moment allowed, relative to the largest and absolute (kg m²;
#: MuJoCo 4.2 refuses a moment below about 1e-14 kg m² as not positive), and the margin of
#: A + B ≥ C, relative to C (MuJoCo refuses a violated triangle, with no tolerance).
MIN_MOMENT = 1e-9
MIN_MOMENT_ABSOLUTE = 1e-13
TRIANGLE_MARGIN = 1e-10


# --------------------------------------------------------------------------------- parts
@dataclass
class Part:
    """A moving part of a wing: ``mass`` (kg), ``centre`` (3, m, [span, chord, normal] from
    the hinge) and ``inertia`` (3×3, kg m², about the centre, in [span, chord, normal])."""
    mass: float
    centre: np.ndarray
    inertia: np.ndarray

    def __post_init__(self):
        self.mass = float(self.mass)
        self.centre = np.asarray(self.centre, dtype=float).reshape(3)
        self.inertia = np.asarray(self.inertia, dtype=float).reshape(3, 3)


@dataclass
class Parts:
    """The rigid bodies of the vehicle, lengths from O in fwmav's body frame.

    Attributes
    ----------
    torso_mass : float
        kg.
    torso_centre : ndarray (3,)
        m, the torso's centre of mass from O.
    torso_inertia : ndarray (3, 3)
        kg m², about the torso's centre, body axes.
    hinge : ndarray (3,)
        m, the right wing's hinge from O; the left one is (x, −y − 2 y_O, z), y_O =
        ``centre_of_mass[1]``: the right one with y negated about the body origin
        (:meth:`hinges`).
    spar, membrane : Part
        Each wing's leading edge (stroke only) and membrane (stroke and rotation), in local
        axes; the right wing's are the mirror images of the left's, so one set serves both.
    armature : float
        kg m², added to each stroke joint's diagonal: the rotor reflected, N² η J_rotor.
    centre_of_mass : ndarray (3,)
        m, O from the body origin (only its y enters, through the left hinge).
    """
    torso_mass: float
    torso_centre: np.ndarray
    torso_inertia: np.ndarray
    hinge: np.ndarray
    spar: Part
    membrane: Part
    armature: float = 0.0
    centre_of_mass: np.ndarray = field(default_factory=lambda: np.zeros(3))

    def __post_init__(self):
        self.torso_mass = float(self.torso_mass)
        self.torso_centre = np.asarray(self.torso_centre, dtype=float).reshape(3)
        self.torso_inertia = np.asarray(self.torso_inertia, dtype=float).reshape(3, 3)
        self.hinge = np.asarray(self.hinge, dtype=float).reshape(3)
        self.centre_of_mass = np.asarray(self.centre_of_mass, dtype=float).reshape(3)
        self.armature = float(self.armature)

    @property
    def mass(self):
        """kg, torso + 2 × (spar + membrane)."""
        return self.torso_mass + 2.0 * (self.spar.mass + self.membrane.mass)

    def hinges(self):
        """``(left, right)`` hinges from O, m, body frame."""
        h = self.hinge
        return np.array([h[0], -h[1] - 2.0 * self.centre_of_mass[1], h[2]]), h.copy()

    def zero_angle_centre(self):
        """m, the system's centre of mass from O with the wings at φ = ψ = 0."""
        total = self.torso_mass * self.torso_centre
        for side, hinge in zip((-1.0, 1.0), self.hinges()):
            a = local_axes(side)
            for part in (self.spar, self.membrane):
                total = total + part.mass * (hinge + a @ part.centre)
        return total / self.mass


@dataclass
class Actuator:
    """A wing's motor, spring and rotation stops (SI; the motor's at the motor):
    ``resistance`` R, ``torque_constant`` K_t, ``gear_ratio`` N, ``efficiency`` η,
    ``rotor_inertia`` J_rotor, ``damping`` b, ``friction`` f, ``stroke_spring`` k (at the
    wing), ``stop_stiffness`` k_s, ``stop_damping`` c_s, ``rotation_limit`` ψ_s (rad)."""
    resistance: float
    torque_constant: float
    gear_ratio: float
    efficiency: float
    rotor_inertia: float
    damping: float
    friction: float
    stroke_spring: float
    stop_stiffness: float
    stop_damping: float
    rotation_limit: float

    @property
    def armature(self):
        """kg m², N² η J_rotor: the rotor's inertia reflected on the stroke."""
        return self.gear_ratio ** 2 * self.efficiency * self.rotor_inertia


def local_axes(side):
    """A (3×3): the columns are a part's [span, chord, normal] at zero angles, in its body
    frame (= the torso's axes), on ``side`` (±1): (0, s, 0), e_z, e_φ = (1, 0, 0)."""
    return np.array([[0.0, 0.0, 1.0], [side, 0.0, 0.0], [0.0, 1.0, 0.0]])


def _require(obj, path):
    """``obj.a.b...`` for ``path`` "a.b...", or a clear error naming what is missing."""
    value = obj
    for name in path.split("."):
        if not hasattr(value, name) or getattr(value, name) is None:
            raise AttributeError(
                f"mujoco_reference: the vehicle has no `vehicle.{path}` (missing `{name}`); "
                f"the adapter needs the multibody fields of [vehicle.flapping] (torso.mass, "
                f"torso.centre, torso.inertia 3x3, centre_of_mass, wing.hinge, leading_edge "
                f"and membrane with 3x3 inertia, actuator); use flappy_parts() until then")
        value = getattr(value, name)
    return value


def _matrix(value, path):
    a = np.asarray(value, dtype=float)
    if a.shape != (3, 3):
        raise ValueError(f"mujoco_reference: `vehicle.{path}` has shape {a.shape}: must be a "
                         f"3x3 list (the tensor in the part's axes, products included)")
    return a


def actuator_of(vehicle):
    """The :class:`Actuator` of a vehicle's ``[vehicle.flapping.actuator]`` and
    ``rotation_limit``."""
    a = _require(vehicle, "flapping.actuator")
    names = ("resistance", "torque_constant", "gear_ratio", "efficiency", "rotor_inertia",
             "damping", "friction", "stroke_spring", "stop_stiffness", "stop_damping")
    return Actuator(**{n: float(_require(vehicle, f"flapping.actuator.{n}")) for n in names},
                    rotation_limit=float(_require(vehicle, "flapping.rotation_limit")))


def parts_of(vehicle):
    """The :class:`Parts` of an fwmav vehicle (``fwmav.vehicle.model.load_vehicle``), from
    ``[vehicle.flapping]``: lengths there are from the body origin, here from O =
    ``centre_of_mass`` (point − centre_of_mass); the parts' centres stay from the hinge."""
    com = np.asarray(_require(vehicle, "flapping.centre_of_mass"), dtype=float)
    parts = {}
    for key, path in (("spar", "leading_edge"), ("membrane", "membrane")):
        parts[key] = Part(float(_require(vehicle, f"flapping.{path}.mass")),
                          np.asarray(_require(vehicle, f"flapping.{path}.centre"), float),
                          _matrix(_require(vehicle, f"flapping.{path}.inertia"),
                                  f"flapping.{path}.inertia"))
    return Parts(
        torso_mass=float(_require(vehicle, "flapping.torso.mass")),
        torso_centre=np.asarray(_require(vehicle, "flapping.torso.centre"), float) - com,
        torso_inertia=_matrix(_require(vehicle, "flapping.torso.inertia"),
                              "flapping.torso.inertia"),
        hinge=np.asarray(_require(vehicle, "flapping.wing.hinge"), float) - com,
        armature=actuator_of(vehicle).armature, centre_of_mass=com, **parts)


#: The shipped vehicle's actuator (flapping-hummingbird.toml, [vehicle.flapping.actuator]).
FLAPPY_ACTUATOR = Actuator(resistance=12.4, torque_constant=1.75e-3, gear_ratio=10.0,
                           efficiency=0.9, rotor_inertia=7.03e-10, damping=9.74e-9,
                           friction=2e-5, stroke_spring=0.013384, stop_stiffness=0.2,
                           stop_damping=4e-5, rotation_limit=0.7854)


def _flappy_local(centre, ixx, iyy, izz, ixy, iyz, ixz):
    """A left link of Flappy's URDF (Flappy's frame x forward, y left, z up, e-3 m and e-9
    kg m²) in fwmav's local axes: span = +y, chord = −z, normal = +x."""
    x, y, z = centre
    inertia = np.array([[iyy, -iyz, ixy], [-iyz, izz, -ixz], [ixy, -ixz, ixx]]) * 1e-9
    return np.array([y, -z, x]) * 1e-3, inertia


def flappy_parts(actuator=FLAPPY_ACTUATOR):
    """The :class:`Parts` of Flappy from its URDF (purdue-biorobotics/flappy,
    flapper_sc_nominal.urdf), O the centre of mass at zero angles computed from them
    ((0.1252, −0.0007, −0.2977) mm from the body origin). A vector (x, y, z) of Flappy's is
    (x, −y, −z) in fwmav's body frame; the left hinge at Flappy's (0, 13.95, 18.9913) mm is
    the right one at (0, 13.95, −18.9913) mm here (the vehicle file rounds it to −18.99)."""
    spar = Part(0.7081e-3, *_flappy_local((-0.2837, 3.3023, -6.3984), 132.8411, 47.7258,
                                          90.6904, -0.0416, 12.5149, -0.4990))
    membrane = Part(0.0626e-3, *_flappy_local((0.0024, 37.3242, -9.8917), 21.4402, 2.2204,
                                              19.2209, -0.0000, 0.1968, -0.0001))
    p = np.diag([1.0, -1.0, -1.0])
    torso = np.array([[4238.1285, -76.8896, 16.5500], [-76.8896, 3970.1646, 0.3011],
                      [16.5500, 0.3011, 2440.9505]]) * 1e-9
    origin = Parts(torso_mass=10.9067e-3, torso_centre=p @ np.array([0.1797, 0.0008, -1.3998])
                   * 1e-3, torso_inertia=p @ torso @ p, hinge=np.array([0.0, 13.95e-3,
                   -18.9913e-3]), spar=spar, membrane=membrane, armature=actuator.armature)
    com = origin.zero_angle_centre()      # from the body origin (O of `origin` is there)
    return Parts(torso_mass=origin.torso_mass, torso_centre=origin.torso_centre - com,
                 torso_inertia=origin.torso_inertia, hinge=origin.hinge - com, spar=spar,
                 membrane=membrane, armature=origin.armature, centre_of_mass=com)


# --------------------------------------------------------------------------------- model
def physical_inertia(inertia):
    """``(tensor, note)``: ``inertia`` (3×3) moved minimally so that MuJoCo accepts it, and
    what was changed ("" if nothing).

    MuJoCo refuses a principal moment that is not positive (below ~1e-14 kg m²) and moments
    violating A + B ≥ C, both of which a tensor on the boundary (a rod, a thin plate) can do
    by rounding. In principal axes a moment below max(MIN_MOMENT × the largest,
    MIN_MOMENT_ABSOLUTE) is raised to it, then, if e0 + e1 < e2 (1 + TRIANGLE_MARGIN),
    (e0, e1, e2) → (e0 + δ, e1 + δ, e2 − δ) with the smallest such δ (to within the margin,
    the closest tensor on it in the Frobenius norm). Flappy's URDF tensors need neither."""
    inertia = 0.5 * (np.asarray(inertia, float) + np.asarray(inertia, float).T)
    e, v = np.linalg.eigh(inertia)
    if e[2] <= 0.0:
        raise ValueError(f"inertia {inertia.tolist()} has no positive moment")
    new = np.maximum(e, max(MIN_MOMENT * e[2], MIN_MOMENT_ABSOLUTE))
    deficit = new[2] * (1.0 + TRIANGLE_MARGIN) - new[0] - new[1]
    if deficit > 0.0:
        delta = deficit / (3.0 + TRIANGLE_MARGIN)
        new += (delta, delta, -delta)
    if np.array_equal(new, e):
        return inertia, ""
    note = (f"principal moments {e.tolist()} -> {new.tolist()} kg m2 "
            f"(largest change {np.abs(new - e).max() / e[2]:.1e} of the largest)")
    return (v * new) @ v.T, note


def _numbers(values):
    return " ".join(repr(float(x)) for x in np.ravel(values))


def _inertial(mass, centre, inertia, indent):
    """An ``<inertial>`` element (centre and tensor in the body's frame), with an XML comment
    if the tensor had to be moved (:func:`physical_inertia`)."""
    tensor, note = physical_inertia(inertia)
    full = (tensor[0, 0], tensor[1, 1], tensor[2, 2], tensor[0, 1], tensor[0, 2], tensor[1, 2])
    comment = f"{indent}<!-- adjusted for MuJoCo: {note} -->\n" if note else ""
    return (f'{comment}{indent}<inertial pos="{_numbers(centre)}" mass="{float(mass)!r}" '
            f'fullinertia="{_numbers(full)}"/>\n')


def build_mjcf(parts):
    """The MJCF text of the vehicle: the torso on a free joint (frame origin O, fwmav's body
    axes), per wing (left then right) the spar on the stroke hinge and the membrane on the
    rotation hinge (R1), each with its explicit inertia rotated into its body's frame (R2).
    No gravity, contacts, limits or damping: every force is applied by hand."""
    lines = ['<mujoco model="fwmav-reference">\n',
             '  <compiler angle="radian" inertiafromgeom="false" alignfree="false"/>\n',
             '  <option gravity="0 0 0">\n',
             '    <flag contact="disable" gravity="disable"/>\n',
             '  </option>\n',
             '  <worldbody>\n',
             '    <body name="torso" pos="0 0 0">\n',
             '      <freejoint name="base"/>\n',
             _inertial(parts.torso_mass, parts.torso_centre, parts.torso_inertia, "      ")]
    for name, side, hinge in zip(("left", "right"), (-1.0, 1.0), parts.hinges()):
        a = local_axes(side)
        lines += [f'      <body name="spar_{name}" pos="{_numbers(hinge)}">\n',
                  f'        <joint name="stroke_{name}" type="hinge" pos="0 0 0" '
                  f'axis="0 0 {-side!r}" armature="{parts.armature!r}"/>\n',
                  _inertial(parts.spar.mass, a @ parts.spar.centre,
                            a @ parts.spar.inertia @ a.T, "        "),
                  f'        <body name="membrane_{name}" pos="0 0 0">\n',
                  f'          <joint name="rotation_{name}" type="hinge" pos="0 0 0" '
                  f'axis="0 1 0"/>\n',
                  _inertial(parts.membrane.mass, a @ parts.membrane.centre,
                            a @ parts.membrane.inertia @ a.T, "          "),
                  '        </body>\n',
                  '      </body>\n']
    lines += ['    </body>\n', '  </worldbody>\n', '</mujoco>\n']
    return "".join(lines)


def build_model(parts):
    """The :class:`mujoco.MjModel` of :func:`build_mjcf`."""
    return mujoco.MjModel.from_xml_string(build_mjcf(parts))


def _wing_indices(model):
    """qpos and dof addresses of (stroke_left, rotation_left, stroke_right, rotation_right)."""
    names = ("stroke_left", "rotation_left", "stroke_right", "rotation_right")
    ids = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n) for n in names]
    qpos = np.array([model.jnt_qposadr[i] for i in ids])
    dof = np.array([model.jnt_dofadr[i] for i in ids])
    assert model.jnt_qposadr[0] == 0 and model.jnt_dofadr[0] == 0     # the free joint first
    return qpos, dof


# ------------------------------------------------------------------------------- the grid
def _grid(start, frequency, fractions, t_end, steps_per_wingbeat):
    """The step grid from t = 0 to ``t_end``: every wingbeat (from ``start``, period T = 1/f)
    cut at 0, σT for each σ of ``fractions`` and T, each part given
    max(1, round(steps_per_wingbeat × its length / T)) equal steps.

    Returns ``(beat, tau0, tau1, edge)`` per step: its wingbeat k (t = start + k T + τ), its
    ends τ0 < τ1 in that wingbeat and whether τ1 is a cut (a reversal: read its left limit).
    """
    period = 1.0 / frequency
    cuts = sorted({0.0, period, *(float(s) * period for s in fractions)})  # as kinematics.py
    beat, tau0, tau1, edge = [], [], [], []
    slack = 1e-12 * period                  # t_end within it of a cut is that cut
    k = math.floor((0.0 - start) * frequency)
    while start + k * period < t_end - slack:
        for a, b in zip(cuts[:-1], cuts[1:]):
            ta, tb = start + k * period + a, start + k * period + b
            lo = max(a, -start - k * period) if ta < 0.0 else a       # t = 0 inside a part
            hi, cut = (b, True) if tb <= t_end + slack else (t_end - start - k * period, False)
            if hi - lo <= slack or tb <= 0.0:
                continue
            n = max(1, round(steps_per_wingbeat * (hi - lo) / period))
            points = lo + (hi - lo) * np.arange(n + 1) / n
            points[-1] = hi
            beat += [k] * n
            tau0 += list(points[:-1])
            tau1 += list(points[1:])
            edge += [False] * (n - 1) + [cut]
        k += 1
    return np.array(beat), np.array(tau0), np.array(tau1), np.array(edge)


# ------------------------------------------------------------------------------- sampling
def _quat_rate(q, w):
    """½ q ⊗ (0, ω): the rate of the quaternion q (body to world) at body rate ω (floats)."""
    q0, q1, q2, q3 = q
    a, b, c = w
    return (0.5 * (-q1 * a - q2 * b - q3 * c), 0.5 * (q0 * a + q2 * c - q3 * b),
            0.5 * (q0 * b + q3 * a - q1 * c), 0.5 * (q0 * c + q1 * b - q2 * a))


def euler_of(xmat):
    """fwmav's Euler angles (θ1, θ2, θ3), rad, of the body-to-world rotation ``xmat``
    (9 or 3×3): R_BI = xmatᵀ = R_x(θ1) R_y(θ2) R_z(θ3), so R_BI[0,2] = −sin θ2,
    R_BI[1,2] / R_BI[2,2] = tan θ1 and R_BI[0,1] / R_BI[0,0] = tan θ3."""
    r = np.asarray(xmat, float).reshape(3, 3).T
    return np.array([math.atan2(r[1, 2], r[2, 2]), -math.asin(max(-1.0, min(1.0, r[0, 2]))),
                     math.atan2(r[0, 1], r[0, 0])])


class _Recorder:
    """The samples of a run: the state of MuJoCo's data (after position and velocity stages)
    at each step boundary."""

    def __init__(self, samples, wings):
        self.rows = {k: np.empty((samples, 3)) for k in
                     ("position", "euler", "velocity", "omega", "com", "momentum",
                      "angular_momentum")}
        self.t = np.empty(samples)
        self.wings = np.empty((samples, 8)) if wings else None
        self.i = 0

    def take(self, model, data, t, mass, qadr, dadr):
        mujoco.mj_subtreeVel(model, data)
        r, i = self.rows, self.i
        self.t[i] = t
        r["position"][i] = data.qpos[0:3]
        r["euler"][i] = euler_of(data.xmat[1])
        r["velocity"][i] = data.qvel[0:3]
        r["omega"][i] = data.qvel[3:6]
        r["com"][i] = data.subtree_com[1]
        r["momentum"][i] = mass * data.subtree_linvel[1]
        r["angular_momentum"][i] = data.subtree_angmom[1]
        if self.wings is not None:
            for w in range(2):
                self.wings[i, 4 * w:4 * w + 4] = (data.qpos[qadr[2 * w]], data.qvel[dadr[2 * w]],
                                                  data.qpos[qadr[2 * w + 1]],
                                                  data.qvel[dadr[2 * w + 1]])
        self.i += 1

    def result(self):
        out = {"t": self.t, **self.rows}
        for k in (0, 2):                                   # roll and yaw continuous
            out["euler"][:, k] = np.unwrap(out["euler"][:, k])
        if self.wings is not None:
            out["wings"] = self.wings
        return out


def _rk4(rhs, y, grid, period, start, record):
    """Classical RK4 over the steps of ``grid`` (:func:`_grid`); ``rhs(k, τ, y)`` is dy/dt at
    t = start + k T + τ and leaves MuJoCo's data at that state; ``record(t)`` takes a sample
    of it. The quaternion y[3:7] is normalised after each step."""
    for k, a, b, edge in zip(*grid):
        h = b - a
        mid = a + 0.5 * h
        end = b * (1.0 - LEFT) if edge else b
        k1 = rhs(k, a, y)
        record(start + k * period + a)
        k2 = rhs(k, mid, y + 0.5 * h * k1)
        k3 = rhs(k, mid, y + 0.5 * h * k2)
        k4 = rhs(k, end, y + h * k3)
        y = y + h / 6.0 * (k1 + 2.0 * (k2 + k3) + k4)
        y[3:7] /= np.linalg.norm(y[3:7])
    k, b = grid[0][-1], grid[2][-1]
    rhs(k, b, y)
    record(start + k * period + b)
    return y


# ------------------------------------------------------------------------------ flights
def prescribed_flight(parts, cycle, t_end, steps_per_wingbeat):
    """The base in free flight in vacuum under wings moving exactly as fwmav's prescribed
    kinematics, from rest (O at the origin, identity attitude, zero base velocity) at t = 0.

    Wing w (0 left, 1 right) follows ``wing_angles(τ, f, Φ, φ0, σ, ψm, C, δ)`` of its block
    of ``cycle`` (:func:`fwmav.vehicle.flapping.layout.cycle_from_commands`), τ = t −
    cycle[C_START] within the wingbeat; only the base is integrated, by (R3) and RK4 on
    about ``steps_per_wingbeat`` steps a wingbeat, every reversal of either wing a step
    boundary (the last stage of the step before it reads φ̈ on the near side).

    Returns a dict of arrays, one row per step boundary (t = 0 included): ``t`` (s);
    ``position`` (of O, world, m), ``euler`` (fwmav's θ1, θ2, θ3, rad), ``velocity`` (of O,
    world, m/s), ``omega`` (body frame, rad/s), ``com`` (system centre of mass, world, m),
    ``momentum`` (system linear momentum, world, kg m/s) and ``angular_momentum`` (about
    the system centre of mass, world, kg m²/s), the last three from MuJoCo's subtree sums.

    Cost and accuracy (Flappy, 20 wingbeats, 2-core machine): at 2000 steps a wingbeat
    about 6 s; the final pose agrees with 4000 steps' to 1e-10 (symmetric wingbeat) and
    4e-9 (split cycle's attitude) of itself, and the momenta hold to 1e-10 of the torso's.
    """
    model = build_model(parts)
    data = mujoco.MjData(model)
    qadr, dadr = _wing_indices(model)
    nv = model.nv
    full = np.zeros((nv, nv))
    mass = float(model.body_subtreemass[1])
    freq, start = float(cycle[C_FREQUENCY]), float(cycle[C_START])
    period = 1.0 / freq
    wing = [tuple(float(cycle[base + o]) for o in (W_AMPLITUDE, W_BIAS, W_FRACTION, W_PITCH,
                                                   W_SHARPNESS, W_PHASE))
            for base in (C_LEFT, C_RIGHT)]
    assert list(qadr) == [7, 8, 9, 10] and list(dadr) == [6, 7, 8, 9]
    jacc, acc = np.empty(4), np.empty(6)

    qpos, qvel, bias = data.qpos, data.qvel, data.qfrc_bias

    def rhs(k, tau, y):
        for w in range(2):
            phi, dphi, ddphi, psi, dpsi, ddpsi = wing_angles(tau, freq, *wing[w])
            qpos[qadr[2 * w]], qpos[qadr[2 * w + 1]] = phi, psi
            qvel[dadr[2 * w]], qvel[dadr[2 * w + 1]] = dphi, dpsi
            jacc[2 * w], jacc[2 * w + 1] = ddphi, ddpsi
        v = y.tolist()
        norm = math.sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6])
        qpos[0:7] = y[0:7]
        qpos[3:7] /= norm
        qvel[0:6] = y[7:13]
        mujoco.mj_fwdPosition(model, data)
        mujoco.mj_fwdVelocity(model, data)
        mujoco.mj_fullM(model, data, full)
        rows = -bias[0:6] - full[0:6, 6:] @ jacc
        base = full[0:6, 0:6].copy()
        mujoco.mju_cholFactor(base, 0.0)
        mujoco.mju_cholSolve(acc, base, rows)
        dy = np.empty(13)
        dy[0:3] = y[7:10]
        dy[3:7] = _quat_rate(v[3:7], v[10:13])
        dy[7:13] = acc
        return dy

    grid = _grid(start, freq, (wing[0][2], wing[1][2]), t_end, steps_per_wingbeat)
    rec = _Recorder(len(grid[0]) + 1, wings=False)
    y = np.zeros(13)
    y[3] = 1.0
    _rk4(rhs, y, grid, period, start, lambda t: rec.take(model, data, t, mass, qadr, dadr))
    return rec.result()


def stroke_force(actuator, voltage, phi, dphi, efficiency_on_losses=True):
    """N m, the generalized force on a stroke joint:
    N η [K_t (V − N K_t φ̇)/R − b N φ̇ − f tanh(φ̇/ε)] − k φ (ε = FRICTION_RATE); with
    ``efficiency_on_losses`` False, η only on the motor's torque (N² b φ̇ and N f tanh)."""
    a = actuator
    n, kt = a.gear_ratio, a.torque_constant
    motor = kt * (voltage - n * kt * dphi) / a.resistance
    losses = a.damping * n * dphi + a.friction * math.tanh(dphi / FRICTION_RATE)
    eta_losses = a.efficiency if efficiency_on_losses else 1.0
    return n * (a.efficiency * motor - eta_losses * losses) - a.stroke_spring * phi


def stop_force(actuator, psi, dpsi, mode=None):
    """N m, the generalized force of the rotation stops: at a depth d = |ψ| − ψ_s > 0,
    −sign(ψ) k_s d − c_s min(d/d_0, 1) ψ̇ (d_0 = STOP_DEPTH), else 0.

    ``mode`` (:func:`stop_mode`) freezes the branch: 0 free, ±1 the ramp 0 < d < d_0, ±2
    beyond it, the sign that of ψ; the branch's formula then holds past its ends (d from
    s ψ), so that the force is smooth over a step that ends on a switch."""
    if mode is None:
        mode = stop_mode(actuator, psi, 0.0, tie=0.0)
    if mode == 0:
        return 0.0
    s = 1.0 if mode > 0 else -1.0
    depth = s * psi - actuator.rotation_limit
    ramp = depth / STOP_DEPTH if abs(mode) == 1 else 1.0
    return -s * actuator.stop_stiffness * depth - actuator.stop_damping * ramp * dpsi


def _region(depth, rate, tie):
    """0 free, 1 ramp, 2 beyond: the part of the stop law at ``depth`` d; within ``tie`` of
    a switch (0 or d_0), the part ḋ = ``rate`` heads into."""
    for r, edge in ((0, 0.0), (1, STOP_DEPTH)):
        if abs(depth - edge) <= tie:
            return r + 1 if rate > 0.0 else r
        if depth < edge:
            return r
    return 2


def stop_mode(actuator, psi, dpsi, tie=1e-11):
    """The branch of :func:`stop_force` at (ψ, ψ̇): 0, ±1 or ±2 (see there); at a switch
    (within ``tie`` rad), the branch the motion enters."""
    s = 1.0 if psi >= 0.0 else -1.0
    return int(s) * _region(abs(psi) - actuator.rotation_limit, s * dpsi, tie)


def _stiff_rate(actuator, inertia, mode, psi, dpsi, dphi, ddphi):
    """1/s, the fastest rate of a wing's forces at its state (it sets the substeps of
    :func:`motor_flight`, not its equations): the stops' (branch ``mode``, :func:`stop_mode`)
    √(κ/J) and γ/J, with κ = k_s + c_s |ψ̇|/d_0 and γ = c_s d/d_0 in the ramp, k_s and c_s
    beyond it, J the membrane's ``inertia`` about the span at the hinge; and within the
    friction window |φ̇| < FRICTION_WINDOW ε the tanh's turnover (|φ̈|/ε) sech^0.4(φ̇/ε)."""
    rate = 0.0
    if mode:
        a = actuator
        depth = abs(psi) - a.rotation_limit
        if abs(mode) == 1:
            stiffness = a.stop_stiffness + a.stop_damping * abs(dpsi) / STOP_DEPTH
            damping = a.stop_damping * max(depth, 0.0) / STOP_DEPTH
        else:
            stiffness, damping = a.stop_stiffness, a.stop_damping
        rate = max(math.sqrt(stiffness / inertia), damping / inertia)
    x = abs(dphi) / FRICTION_RATE
    if x < FRICTION_WINDOW:
        # the k-th time derivative of tanh(φ̇/ε) is ~ (|φ̈|/ε)^k sech²(φ̇/ε): the rate whose
        # fifth power is the fifth derivative's (RK4's local error)
        rate = max(rate, abs(ddphi) / FRICTION_RATE * (2.0 / (math.exp(x) + math.exp(-x)))
                   ** FRICTION_TAPER)
    return rate


def _illinois(g, g0, g1, tolerance=1e-14, iterations=60):
    """θ in (0, 1] with g(θ) = 0 (g(0) = ``g0``, g(1) = ``g1`` of opposite signs), by the
    Illinois variant of regula falsi; returns ``(θ, value at θ)``."""
    a, b, fa, fb, side = 0.0, 1.0, g0, g1, 0
    x, fx = b, fb
    for _ in range(iterations):
        x = (a * fb - b * fa) / (fb - fa)
        fx = g(x)
        if abs(fx) <= tolerance or b - a <= 1e-15:
            break
        if (fx > 0.0) == (fb > 0.0):
            b, fb = x, fx
            if side == -1:
                fa *= 0.5
            side = -1
        else:
            a, fa = x, fx
            if side == 1:
                fb *= 0.5
            side = 1
    return x, fx


def motor_flight(parts, vehicle_or_actuator, drive, wings0, t_end, steps_per_wingbeat, *,
                 efficiency_on_losses=True, resolved_rate=None):
    """All ten degrees of freedom free in vacuum, the wings driven by their motors: from the
    base at rest (O at the origin, identity attitude) and the wings at ``wings0`` (8,),
    (φ, φ̇, ψ, ψ̇) left then right, at t = 0.

    The drive (:func:`fwmav.vehicle.flapping.dynamics.pack_drive`) gives each wing its
    voltage ``drive_voltage(t, drive, D_LEFT or D_RIGHT)``; the generalized forces
    (:func:`stroke_force` on φ, :func:`stop_force` on ψ) go into qfrc_applied and (R4) is
    integrated on (qpos, qvel) by RK4 on about ``steps_per_wingbeat`` steps a wingbeat, the
    kinks of each wing's voltage (its phase's reversals) on step boundaries. The stops'
    law switches where d = 0 and d = d_0: within a step its branch is frozen, and a step
    that would cross a switch is cut there (the crossing of the RK4 step located by regula
    falsi to 1e-14 rad), so that RK4 keeps its fourth order. The rotor enters only as the
    armature ``parts.armature`` on the stroke joints (its reaction torque on the body is
    left out, as in fwmav). ``vehicle_or_actuator`` is an :class:`Actuator` or a vehicle
    with ``[vehicle.flapping.actuator]``.

    Where a wing's forces are faster than ``resolved_rate`` (rad/s; by default
    RESOLVED_WINGBEATS 2π f) — the stops' spring and damping, and the friction's tanh near
    φ̇ = 0 (:func:`_stiff_rate`) — a step is cut into ⌈rate / resolved_rate⌉ equal substeps,
    a number independent of ``steps_per_wingbeat``, so that doubling it halves every step.

    Returns the dict of :func:`prescribed_flight` (sampled at the grid's steps, not at the
    substeps or cuts) and ``wings`` (samples, 8), fwmav's (φ, φ̇, ψ, ψ̇) left then right;
    ``switches`` and ``refined`` count the steps cut at a switch of the stops and the
    refined steps.

    ``efficiency_on_losses`` True (fwmav's (D1)) puts η on all of the motor's torque, False
    on K_t i only. Cost and accuracy (Flappy at 10 V from rest, 20 wingbeats, 2-core
    machine, in vacuum the stroke grows to 4.5 rad peak to peak): at 4000 steps a wingbeat
    about 30 s, the final position within 1.3e-7 of itself (3.7e-8 of its largest, 3e-11 m:
    the centre of mass's drift), the attitude within 1e-8, the wings within 5e-12 rad; at
    8000 about 60 s and 8e-9 (fourth order: ×16 for each doubling).
    """
    act = (vehicle_or_actuator if isinstance(vehicle_or_actuator, Actuator)
           else actuator_of(vehicle_or_actuator))
    if not math.isclose(act.armature, parts.armature, rel_tol=1e-12, abs_tol=0.0):
        raise ValueError(f"parts.armature = {parts.armature!r} kg m2 differs from the "
                         f"actuator's N^2 eta J_rotor = {act.armature!r}")
    model = build_model(parts)
    data = mujoco.MjData(model)
    qadr, dadr = _wing_indices(model)
    assert list(qadr) == [7, 8, 9, 10] and list(dadr) == [6, 7, 8, 9]
    mass = float(model.body_subtreemass[1])
    drive = np.asarray(drive, dtype=float)
    freq, start = float(drive[D_FREQUENCY]), float(drive[D_START])
    period = 1.0 / freq
    nq, nv = model.nq, model.nv
    psi_at, rate_at = (8, 10), (nq + 7, nq + 9)          # ψ and ψ̇ of each wing in y

    qpos, qvel, qfrc, qacc = data.qpos, data.qvel, data.qfrc_applied, data.qacc
    # stroke_force and stop_force inlined (checked against them below):
    # Q_φ = c_v V − c_d φ̇ − c_f tanh(φ̇/ε) − k φ
    n, eta, kt = act.gear_ratio, act.efficiency, act.torque_constant
    eta_losses = eta if efficiency_on_losses else 1.0
    c_v, c_f = n * eta * kt / act.resistance, n * eta_losses * act.friction
    c_d = n * eta * n * kt * kt / act.resistance + n * eta_losses * act.damping * n
    spring, limit, k_s, c_s = act.stroke_spring, act.rotation_limit, act.stop_stiffness, \
        act.stop_damping
    for args in ((3.7, 1.3, 210.0, 0.8, -40.0, 2), (-2.0, -0.4, -0.2, -0.79, 3.0, -1)):
        v, phi, dphi, psi, dpsi, mode = args
        inline = (c_v * v - c_d * dphi - c_f * math.tanh(dphi / FRICTION_RATE) - spring * phi)
        assert math.isclose(inline, stroke_force(act, v, phi, dphi, efficiency_on_losses),
                            rel_tol=1e-13)

    def rhs(k, tau, y, modes):
        t = start + k * period + tau
        v = y.tolist()
        norm = math.sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6])
        qpos[:] = y[:nq]
        qpos[3], qpos[4], qpos[5], qpos[6] = v[3] / norm, v[4] / norm, v[5] / norm, v[6] / norm
        qvel[:] = y[nq:]
        for w in range(2):
            phi, dphi = v[7 + 2 * w], v[nq + 6 + 2 * w]
            qfrc[6 + 2 * w] = (c_v * drive_voltage(t, drive, D_LEFT + 3 * w) - c_d * dphi
                               - c_f * math.tanh(dphi / FRICTION_RATE) - spring * phi)
            mode = modes[w]
            if mode:
                s = 1.0 if mode > 0 else -1.0
                depth = s * v[8 + 2 * w] - limit
                ramp = depth / STOP_DEPTH if mode == 1 or mode == -1 else 1.0
                qfrc[7 + 2 * w] = -s * k_s * depth - c_s * ramp * v[nq + 7 + 2 * w]
            else:
                qfrc[7 + 2 * w] = 0.0
        mujoco.mj_forward(model, data)
        return np.concatenate((y[nq:nq + 3], _quat_rate(v[3:7], v[nq + 3:nq + 6]), y[nq + 6:],
                               qacc))

    def step(k, a, h, y, modes, k1):
        mid = a + 0.5 * h
        k2 = rhs(k, mid, y + 0.5 * h * k1, modes)
        k3 = rhs(k, mid, y + 0.5 * h * k2, modes)
        k4 = rhs(k, a + h, y + h * k3, modes)
        out = y + h / 6.0 * (k1 + 2.0 * (k2 + k3) + k4)
        out[3:7] /= np.linalg.norm(out[3:7])
        return out

    def crossing(w, mode, y):
        """The signed distance to the switch wing w's branch ``mode`` leaves by at y, or None
        if y is still in that branch."""
        psi = y[psi_at[w]]
        s = (1.0 if mode > 0 else -1.0) if mode else (1.0 if psi >= 0.0 else -1.0)
        r0, r1 = abs(mode), _region(s * psi - act.rotation_limit, 0.0, 0.0)
        if r1 == r0:
            return None, s
        edge = (0.0, STOP_DEPTH)[r0 if r1 > r0 else r0 - 1]
        return edge, s

    j_rotation = parts.membrane.inertia[0, 0] + parts.membrane.mass * (
        parts.membrane.centre[1] ** 2 + parts.membrane.centre[2] ** 2)
    if resolved_rate is None:
        resolved_rate = RESOLVED_WINGBEATS * 2.0 * math.pi * freq
    y = np.zeros(nq + nv)
    y[3] = 1.0
    w0 = np.asarray(wings0, dtype=float).reshape(8)
    for w in range(2):
        y[7 + 2 * w], y[nq + 6 + 2 * w] = w0[4 * w], w0[4 * w + 1]
        y[8 + 2 * w], y[nq + 7 + 2 * w] = w0[4 * w + 2], w0[4 * w + 3]
    grid = _grid(start, freq, (drive[D_LEFT + 2], drive[D_RIGHT + 2]), t_end,
                 steps_per_wingbeat)
    rec = _Recorder(len(grid[0]) + 1, wings=True)
    switches = 0
    fine = 0
    for k, a, b, _ in zip(*grid):
        cur, first = a, True
        while cur < b:
            modes = tuple(stop_mode(act, y[psi_at[w]], y[rate_at[w]]) for w in range(2))
            k1 = rhs(k, cur, y, modes)
            if first:
                rec.take(model, data, start + k * period + cur, mass, qadr, dadr)
                first = False
            h = b - cur
            factor = 1
            for w in range(2):
                rate = _stiff_rate(act, j_rotation, modes[w], y[psi_at[w]], y[rate_at[w]],
                                   y[nq + 6 + 2 * w], k1[nq + 6 + 2 * w])
                factor = max(factor, math.ceil(rate / resolved_rate - 1e-9))
            if factor > 1 and (b - a) / factor < h:
                h = (b - a) / factor
                fine += 1
            trial = step(k, cur, h, y, modes, k1)
            best = None
            for w in range(2):
                edge, s = crossing(w, modes[w], trial)
                if edge is None:
                    continue

                tried = {}

                def g(theta, w=w, s=s, edge=edge, tried=tried):
                    tried[theta] = step(k, cur, theta * h, y, modes, k1)
                    return s * tried[theta][psi_at[w]] - limit - edge
                theta, _ = _illinois(g, s * y[psi_at[w]] - limit - edge,
                                     s * trial[psi_at[w]] - limit - edge)
                if best is None or theta < best[0]:
                    best = theta, tried.get(theta)
            if best is None or best[0] >= 1.0:
                y, cur = trial, (b if h == b - cur else cur + h)
            else:
                theta = max(best[0], 1e-12)
                y = best[1] if theta == best[0] and best[1] is not None else \
                    step(k, cur, theta * h, y, modes, k1)
                cur += theta * h
                switches += 1
    k, b = grid[0][-1], grid[2][-1]
    rhs(k, b, y, tuple(stop_mode(act, y[psi_at[w]], y[rate_at[w]]) for w in range(2)))
    rec.take(model, data, start + k * period + b, mass, qadr, dadr)
    out = rec.result()
    out["switches"], out["refined"] = switches, fine
    return out


def timed(function, *args, **kwargs):
    """``(result, seconds)`` of one call."""
    t0 = time.perf_counter()
    out = function(*args, **kwargs)
    return out, time.perf_counter() - t0
