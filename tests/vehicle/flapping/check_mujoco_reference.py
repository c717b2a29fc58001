"""Check the MuJoCo reference (:mod:`mujoco_reference`) on Flappy's URDF parts: 20 wingbeats
of free flight in vacuum from the base at rest, under prescribed wings (a hover-like
symmetric wingbeat, and a split cycle with differential and bias) and under motor-driven
wings at 10 V from rest.

Prints, per run: the drift of the system's linear momentum and of its angular momentum about
the centre of mass (MuJoCo's subtree sums), relative to the largest momentum the torso
exchanges with the wings; the centre of mass's largest distance from uniform motion (m); per
wingbeat the mean velocity of O (its displacement over the wingbeat / T) and the change of
roll, pitch and yaw (deg); and the convergence of the reference itself, the final pose at N
and 2N steps a wingbeat (their difference is the N-run's error to within 1/15, RK4), with
the run times.

Run from anywhere: ``python tests/vehicle/flapping/check_mujoco_reference.py [--quick]
[--prescribed-steps N] [--motor-steps N] [--no-prescribed] [--no-motor]`` (--quick: 4
wingbeats and N/4, a smoke run).
"""
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
import mujoco_reference as mr  # noqa: E402
from fwmav.vehicle.flapping.dynamics import pack_drive  # noqa: E402
from fwmav.vehicle.flapping.layout import cycle_from_commands  # noqa: E402
from fwmav.vehicle.kinematics import rotation_body_from_inertial  # noqa: E402

F = 34.0                                    # Hz
AMPLITUDE, PITCH, SHARPNESS = 2.2, 0.785, 3.0
VOLTAGE = 10.0
# steps a wingbeat: the reference's own error below 1e-8 of the final pose (motor at
# 4000: 30 s, 1.3e-7 in position)
N_PRESCRIBED, N_MOTOR = 2000, 8000


def torso_scales(parts, r):
    """The largest linear momentum (kg m/s) and angular momentum about the system's centre
    of mass (kg m²/s) of the torso relative to the system's uniform motion: the momentum the
    wings exchange with it, the scale of the drifts."""
    p0, com0 = r["momentum"][0], r["com"][0]
    v_com = p0 / parts.mass
    lin, ang = 0.0, 0.0
    for i in range(len(r["t"])):
        r_ib = rotation_body_from_inertial(r["euler"][i]).T
        w_world = r_ib @ r["omega"][i]
        arm = r_ib @ parts.torso_centre
        centre = r["position"][i] + arm
        v = r["velocity"][i] + np.cross(w_world, arm) - v_com
        com = com0 + v_com * r["t"][i]
        h = parts.torso_mass * v
        spin = r_ib @ parts.torso_inertia @ r["omega"][i]
        lin = max(lin, np.linalg.norm(h))
        ang = max(ang, np.linalg.norm(spin + np.cross(centre - com, h)))
    return lin, ang


def beat_rows(r, frequency):
    """Indices of the samples at t = k/f."""
    t = r["t"]
    beats = int(round(t[-1] * frequency))
    rows = [int(np.argmin(np.abs(t - k / frequency))) for k in range(beats + 1)]
    assert all(abs(t[i] - k / frequency) < 1e-12 for k, i in enumerate(rows))
    return rows


def attitude_angle(e1, e2):
    """rad, the angle of the rotation between the attitudes of Euler angles e1 and e2."""
    r = rotation_body_from_inertial(e1) @ rotation_body_from_inertial(e2).T
    sin = 0.5 * np.linalg.norm((r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]))
    return math.atan2(sin, 0.5 * (np.trace(r) - 1.0))


def report(label, parts, r, seconds, fine, fine_seconds, n):
    print(f"\n== {label}: {len(r['t']) - 1} steps ({n} a wingbeat), {seconds:.1f} s; "
          f"2N: {fine_seconds:.1f} s")
    p, ang, com, t = r["momentum"], r["angular_momentum"], r["com"], r["t"]
    lin_scale, ang_scale = torso_scales(parts, r)
    dp = np.abs(p - p[0]).max(axis=0)
    dl = np.abs(ang - ang[0]).max(axis=0)
    print(f"linear momentum  p0 = {np.array2string(p[0], precision=4)} kg m/s; max |p - p0| "
          f"= {np.linalg.norm(dp):.2e} = {np.linalg.norm(dp) / lin_scale:.1e} of the torso's "
          f"{lin_scale:.3e}")
    print(f"angular momentum L0 = {np.array2string(ang[0], precision=4)} kg m2/s; max |L - L0| "
          f"= {np.linalg.norm(dl):.2e} = {np.linalg.norm(dl) / ang_scale:.1e} of the torso's "
          f"{ang_scale:.3e}")
    uniform = com[0] + np.outer(t, p[0] / parts.mass)
    drift = np.linalg.norm(com - uniform, axis=1).max()
    print(f"centre of mass from uniform motion: max {drift:.2e} m (it moves at "
          f"{np.linalg.norm(p[0]) / parts.mass:.3e} m/s)")
    rows = beat_rows(r, F)
    x, e = r["position"], np.degrees(r["euler"])
    print(" beat   mean velocity of O (mm/s)                 d roll     d pitch    d yaw (deg)")
    for k in range(len(rows) - 1):
        i, j = rows[k], rows[k + 1]
        v = (x[j] - x[i]) * F * 1e3
        d = e[j] - e[i]
        print(f" {k + 1:4d}  {v[0]:+12.6f} {v[1]:+12.6f} {v[2]:+12.6f}   "
              f"{d[0]:+.3e} {d[1]:+.3e} {d[2]:+.3e}")
    d = np.diff(e[rows], axis=0)
    print(f"per wingbeat: roll {d[:, 0].mean():+.3e} deg (from {d[0, 0]:+.3e} to {d[-1, 0]:+.3e}),"
          f" yaw {d[:, 2].mean():+.3e} deg (from {d[0, 2]:+.3e} to {d[-1, 2]:+.3e}), pitch "
          f"{d[:, 1].mean():+.3e} deg; the angular momentum L0 alone would turn the body by "
          f"{np.degrees(np.linalg.solve(parts.torso_inertia, ang[0])) / F} deg a wingbeat "
          f"(torso inertia, body axes at rest)")
    last = rows[-1]
    dx = np.linalg.norm(x[last] - fine["position"][-1])
    angle = attitude_angle(r["euler"][last], fine["euler"][-1])
    turn = max(attitude_angle(np.zeros(3), q) for q in r["euler"])
    print(f"convergence, final pose at N and 2N: |dx| = {dx:.2e} m = "
          f"{dx / np.linalg.norm(x[last]):.1e} of |x| = {np.linalg.norm(x[last]):.3e} m, "
          f"{dx / np.abs(x).max():.1e} of its largest; attitude {angle:.2e} rad = "
          f"{angle / attitude_angle(np.zeros(3), r['euler'][last]):.1e} of the final turn, "
          f"{angle / turn:.1e} of the largest ({turn:.3e} rad)")
    if "wings" in r:
        print(f"  wings at the end: |d(phi, psi)| = "
              f"{np.abs(r['wings'][last] - fine['wings'][-1])[[0, 2, 4, 6]].max():.2e} rad; "
              f"{r['switches']} stop switches, {r['refined']} refined steps")


def cross_check(parts):
    """Print how the shipped vehicle's parts (:func:`mujoco_reference.parts_of`) differ from
    Flappy's URDF ones, field by field (largest absolute difference), or why they cannot be
    read."""
    from fwmav.vehicle.model import load_vehicle
    try:
        vehicle = load_vehicle("flapping-hummingbird")
        other = mr.parts_of(vehicle)
    except (AttributeError, ValueError) as error:
        print(f"vehicle file: not comparable yet ({error})")
        return
    fields = [("torso_mass", "kg"), ("torso_centre", "m"), ("torso_inertia", "kg m2"),
              ("hinge", "m"), ("centre_of_mass", "m"), ("armature", "kg m2")]
    rows = [(f, u, np.abs(np.asarray(getattr(other, f)) - getattr(parts, f)).max())
            for f, u in fields]
    rows += [(f"{p}.{f}", u, np.abs(np.asarray(getattr(getattr(other, p), f))
                                     - getattr(getattr(parts, p), f)).max())
             for p in ("spar", "membrane") for f, u in (("mass", "kg"), ("centre", "m"),
                                                        ("inertia", "kg m2"))]
    print("flapping-hummingbird.toml against the URDF, largest difference: "
          + ", ".join(f"{f} {d:.2g} {u}" for f, u, d in rows))
    print(f"  the file's O: {np.array2string(other.centre_of_mass * 1e3, precision=5)} mm from "
          f"the body origin, {np.linalg.norm(other.zero_angle_centre()):.1e} m from its own "
          f"parts' centre of mass at zero angles; actuator as FLAPPY_ACTUATOR: "
          f"{mr.actuator_of(vehicle) == mr.FLAPPY_ACTUATOR}")


def _option(name, default):
    """The integer after ``name`` on the command line, or ``default``."""
    return int(sys.argv[sys.argv.index(name) + 1]) if name in sys.argv else default


def main():
    quick = "--quick" in sys.argv
    beats = 4 if quick else 20
    scale = 4 if quick else 1
    n_pres = _option("--prescribed-steps", N_PRESCRIBED // scale)
    n_motor = _option("--motor-steps", N_MOTOR // scale)
    parts = mr.flappy_parts()
    print(f"Flappy's URDF parts: mass {parts.mass * 1e3:.4f} g; O from the body origin "
          f"{np.array2string(parts.centre_of_mass * 1e3, precision=5)} mm; right hinge from O "
          f"{np.array2string(parts.hinge * 1e3, precision=5)} mm; armature "
          f"{parts.armature:.4e} kg m2; MJCF inertias adjusted: "
          f"{mr.build_mjcf(parts).count('adjusted')}")
    cross_check(parts)
    t_end = beats / F
    runs = [
        ("prescribed, symmetric",
         cycle_from_commands(0.0, F, AMPLITUDE, PITCH, SHARPNESS)),
        ("prescribed, split cycle 0.05, differential 0.1, bias 0.05",
         cycle_from_commands(0.0, F, AMPLITUDE, PITCH, SHARPNESS, split_cycle=0.05,
                             differential=0.1, bias=0.05)),
    ]
    for label, cycle in runs if "--no-prescribed" not in sys.argv else ():
        r, s = mr.timed(mr.prescribed_flight, parts, cycle, t_end, n_pres)
        fine, fs = mr.timed(mr.prescribed_flight, parts, cycle, t_end, 2 * n_pres)
        report(label, parts, r, s, fine, fs, n_pres)
    if "--no-motor" in sys.argv:
        return
    drive = pack_drive(0.0, F, VOLTAGE)
    args = (parts, mr.FLAPPY_ACTUATOR, drive, np.zeros(8), t_end)
    r, s = mr.timed(mr.motor_flight, *args, n_motor)
    fine, fs = mr.timed(mr.motor_flight, *args, 2 * n_motor)
    report(f"motor, {VOLTAGE:g} V from rest", parts, r, s, fine, fs, n_motor)
    w = r["wings"]
    rows = beat_rows(r, F)
    i = rows[-2]
    print(f"  last wingbeat: stroke {np.ptp(w[i:, 0]):.4f} / {np.ptp(w[i:, 4]):.4f} rad peak to "
          f"peak (left/right), rotation up to {np.abs(w[i:, 2]).max():.4f} / "
          f"{np.abs(w[i:, 6]).max():.4f} rad")


if __name__ == "__main__":
    main()
