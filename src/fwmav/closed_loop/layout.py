"""The flat parameter vector ``p`` and the closed-loop state vector ``x``.

Compiled code receives every constant of a run in one float64 vector ``p`` (so that
the integrator and the right-hand sides can be cached by numba) and integrates one
state vector ``x``. Nothing in either is numbered by hand: the loop's own entries
are laid out from the declaration :data:`LOOP_PARAMETERS` below, and each component
(controllers, disturbance model, plant, actuators, sensors) lays out its own states and parameters from what it
declares (:mod:`fwmav.components.base`).

State vector (every state the paper integrates is here, none hidden):

====================  ======  ==========================================================
slice                 size    meaning
====================  ======  ==========================================================
``Q``                 3       Euler angles ``x_r1 = q_r`` (rad)
``DQ``                3       Euler-angle rates ``x_r2`` (rad/s)
``QT``                3       position ``x_t1 = q_t`` (m)
``DQT``               3       velocity ``x_t2`` (m/s)
position controller   any     the states its component declares (the observer ``ê_t3``
                              of (69) for the paper's)
attitude controller   any     the states its component declares (observer ``ê_r3``,
                              high-gain observer, RBF weights ...)
disturbance model     any     the states it declares (none for the default)
plant                 any     the states its effectors declare (none for the rigid body)
actuators             any     the states they declare: the applied torques and forces
                              ``u_a`` of the first-order lag, only when the scenario has one
====================  ======  ==========================================================

The states of the two controllers (``x[PLANT_SIZE:controller_end]``) are advanced by the
controllers themselves in sampled-data runs, sample by sample
(:mod:`fwmav.closed_loop.sampled`); the others are integrated with the plant.

Parameter vector: the entries of :data:`LOOP_PARAMETERS` from 0, then the gust table,
then each component's block (its header, then its parameters), which start at
``p[P_POSITION]``, ``p[P_ATTITUDE]``, ``p[P_DISTURBANCE_MODEL]``, ``p[P_PLANT]``,
``p[P_ACTUATOR]`` and ``p[P_SENSOR]`` (sensors declare no states).
"""
import numpy as np
from numba import njit

from ..layouts import offsets

# plant state offsets (the rigid body of eqs. 4-5, 62-63); the components' states follow
Q, DQ, QT, DQT = 0, 3, 6, 9
PLANT_SIZE = 12
TAYLOR_MAX_ORDER = 11

#: The loop's own constants, in order: name, size, meaning (3×3 matrices row-major).
LOOP_PARAMETERS = (
    ("INERTIA", 9, "true I_p"),
    ("MASS", 1, "true m"),
    ("GRAVITY", 1, "g"),
    ("PITCH_LIMIT", 1, "|pitch| (rad) beyond which the run is stopped (T singular at pi/2)"),
    ("STATE_LIMIT", 1, "max |x_i| of the plant state before the run is called diverged"),
    ("POSITION_ERROR_LIMIT", 1, "m, distance from the position reference (79) at which the "
                                "run is stopped as lost (inf: never)"),
    ("REFERENCE", 24, "(4, 6): amplitude, frequency, phase, offset of (78)-(79)"),
    ("DISTURBANCE", 24, "(4, 6) of (80)"),
    ("STEP_TIME", 6, "disturbance step times (s); inf = no step"),
    ("STEP_SIZE", 6, "disturbance step sizes (N m, N)"),
    ("GUSTS", 1, "number G of gust components per axis (table after these entries)"),
    ("HOLD", 6, "commanded inputs held by a sampled-data controller"),
    ("TAYLOR_ORDER", 1, "order of the Taylor polynomial of the smooth disturbance, -1: exact"),
    ("TAYLOR_T0", 1, "its expansion time (s), a sample instant of a sampled-data run"),
    ("TAYLOR", 6 * (TAYLOR_MAX_ORDER + 1), "its coefficients, row m = D^(m)(t0) / m!"),
    ("TAYLOR_EVERY", 1, "samples between two expansions of the polynomial"),
    ("HOLD_EVERY", 1, "samples between two changes of the held command (sampled-data runs; "
                      "a plant's Plant.hold_samples)"),
    ("ATTITUDE", 1, "index of the attitude controller's block"),
    ("POSITION", 1, "index of the position controller's block"),
    ("DISTURBANCE_MODEL", 1, "index of the disturbance model's block"),
    ("PLANT", 1, "index of the plant's block"),
    ("ACTUATOR", 1, "index of the actuators' block"),
    ("SENSOR", 1, "index of the sensors' block"),
    ("WORK", 1, "floats of scratch the components declare (the most of any one)"),
    ("PLANT_OUTPUTS", 2, "where the plant's recorded outputs are in the scratch, and how "
                         "many (Plant.outputs; 0 0: none)"),
    ("PLANT_BREAK", 2, "where the plant writes the next instant its right-hand side jumps "
                       "(its scratch next_break), and 1 if it does (0 0: it does not)"),
    ("EXTERNAL", 12, "torques and their estimates, forces and their estimates, of "
                     "controllers written in plain Python (sampled-data runs)"),
    ("FAULT", 6, "the first error of a component's law: its time, where it was called "
                 "(closed_loop.faults; 0: no error) and the index in p of the arguments it "
                 "was called with (written by the loop, :mod:`.faults`); 1 while the loop "
                 "checks its components' outputs for finiteness (0: it does not); the first "
                 "output found not finite where it does not check (1 + its index in "
                 "faults.OUTPUTS; 0: none) and its time"),
)


_OFFSET, P_FIXED_SIZE = offsets(LOOP_PARAMETERS)
# the offsets as module constants, which numba reads as compile-time constants
(P_INERTIA, P_MASS, P_GRAVITY, P_PITCH_LIMIT, P_STATE_LIMIT, P_POSITION_ERROR_LIMIT,
 P_REFERENCE, P_DISTURBANCE, P_STEP_TIME, P_STEP_SIZE, P_GUSTS, P_HOLD, P_TAYLOR_ORDER,
 P_TAYLOR_T0, P_TAYLOR, P_TAYLOR_EVERY, P_HOLD_EVERY, P_ATTITUDE, P_POSITION,
 P_DISTURBANCE_MODEL, P_PLANT, P_ACTUATOR, P_SENSOR, P_WORK, P_PLANT_OUTPUTS, P_PLANT_BREAK,
 P_EXTERNAL, P_FAULT) = _OFFSET.values()
#: 1 while the loop checks that its components' outputs are finite: only where it is called
#: at a state the run has reached (a sample), not at an integrator's trial states, which a
#: step rejects if they give a non-finite derivative (:mod:`.faults`).
P_CHECK_OUTPUTS = P_FAULT + 3
#: The first output found not finite at a trial state (faults.note_non_finite): code, time.
P_SUSPECT = P_FAULT + 4
#: Floats recorded besides the state when a component's law fails (:mod:`.faults`): a
#: measurement, and the sensors' noise draws or the command (12 each).
FAULT_EXTRA = 24
P_GUST_TABLE = P_FIXED_SIZE     # (G, 3, 6): amplitude, ω, phase per axis


@njit(cache=True)
def gust_offset(p):
    """Index of the gust table ``(G, 3, 6)`` (amplitude, ω, phase per axis) in ``p``."""
    return P_GUST_TABLE


#: The order of the components' states in x (and of their blocks in p).
COMPONENTS = ("position", "attitude", "disturbance", "plant", "actuator", "sensor")
_BLOCK_SLOT = {"attitude": "ATTITUDE", "position": "POSITION", "disturbance": "DISTURBANCE_MODEL",
               "plant": "PLANT", "actuator": "ACTUATOR", "sensor": "SENSOR"}


def parameter_vector(*, inertia, mass, gravity, pitch_limit, state_limit, reference,
                     disturbance, blocks, step_time=np.inf, step_size=0.0, gusts=None,
                     position_error_limit=np.inf, plant_outputs=(0, 0), plant_break=(0, 0),
                     states=0):
    """Pack the constants of one run into the flat vector ``p`` (see the layout above).

    ``blocks`` maps each kind of :data:`COMPONENTS` to its laid-out block
    (:func:`fwmav.components.base.pack_block`, placed from :func:`blocks_start`, in that
    order). The realism entries default to "off": no step or gust. ``plant_outputs``:
    (offset in the scratch, count) of the plant's recorded outputs; ``plant_break``: (offset
    in the scratch, 1) of the next instant the plant's right-hand side jumps, if it says.
    ``states``: the length of the closed-loop state, for which ``p`` ends with room to
    record the arguments of a law that fails (:mod:`.faults`; 0: none).
    """
    gusts = np.zeros((0, 3, 6)) if gusts is None else np.asarray(gusts, dtype=float)
    at = blocks_start(gusts.shape[0])
    values = dict(
        INERTIA=inertia, MASS=mass, GRAVITY=gravity,
        PITCH_LIMIT=pitch_limit, STATE_LIMIT=state_limit,
        POSITION_ERROR_LIMIT=position_error_limit,
        REFERENCE=np.asarray(reference, dtype=float).reshape(4, 6),
        DISTURBANCE=np.asarray(disturbance, dtype=float).reshape(4, 6),
        STEP_TIME=np.broadcast_to(step_time, (6,)), STEP_SIZE=np.broadcast_to(step_size, (6,)),
        GUSTS=gusts.shape[0], TAYLOR_ORDER=-1, TAYLOR_EVERY=1, HOLD_EVERY=1,
        WORK=max(b.scratch_size for b in blocks.values()), PLANT_OUTPUTS=plant_outputs,
        PLANT_BREAK=plant_break)
    parts = []
    for kind in COMPONENTS:
        values[_BLOCK_SLOT[kind]] = at
        parts += [blocks[kind].header, blocks[kind].data]
        at += blocks[kind].header.size + blocks[kind].data.size
    if states:
        values["FAULT"] = (0.0, 0.0, at, 0.0, 0.0, 0.0)
    p = np.zeros(at + (states + FAULT_EXTRA if states else 0))
    for name, value in values.items():
        value = np.asarray(value, dtype=float).ravel()
        p[_OFFSET[name]:_OFFSET[name] + value.size] = value
    p[P_GUST_TABLE:P_GUST_TABLE + gusts.size] = gusts.ravel()
    p[blocks_start(gusts.shape[0]):at] = np.concatenate(parts)
    return p


def blocks_start(n_gusts):
    """Index in ``p`` of the components' blocks, after ``n_gusts`` gust components."""
    return P_GUST_TABLE + 18 * int(n_gusts)
