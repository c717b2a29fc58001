"""``fwmav tethered``: flap a vehicle's wings on a fixed body and write the wrench.

Two drives of the stroke (``--drive``):

- ``prescribed`` (the default): the stroke and rotation follow the commanded kinematics
  (:mod:`fwmav.vehicle.flapping.tethered`); every wingbeat is the same.
- ``motor``: each wing's motor drives its stroke through the stroke spring with the voltage
  V = V0 + V_a cos θ, and the rotation turns passively between its stops
  (:mod:`fwmav.vehicle.flapping.dynamics`). The wings start from rest; the first ``--settle``
  wingbeats (default 20) are run and not written, and ``cycle`` counts wingbeats from rest.

Writes into ``--out DIR`` (:mod:`fwmav.output`: complete or absent, with ``run.json``):

- ``wrench.csv``: one row per wingbeat, ``cycle, Fx, Fy, Fz, Mx, My, Mz``, the wingbeat means
  (N, N m; body frame x forward, y right, z down; about the centre of mass);
- ``wrench-last-cycle.csv``: ``t, Fx, ..., Mz`` at instants of the last wingbeat;
- ``wrench-last-cycle.png``: a figure of it (with the motor drive, also the wings' angles);

and with the motor drive, the wings' motion it found (deg):

- ``wings.csv``: one row per wingbeat of ``wrench.csv``, ``cycle, amplitude_left,
  amplitude_right, bias_left, bias_right, rotation_left, rotation_right``: the peak-to-peak
  stroke, the middle of the stroke (max + min)/2 (> 0 forward) and the peak rotation max |ψ|
  of each wing;
- ``wings-last-cycle.csv``: ``t, stroke_left, rotation_left, stroke_right, rotation_right``,
  the angles φ and ψ at instants of the last wingbeat.
"""
import argparse
import math
import sys
import time
from dataclasses import dataclass

from ..errors import ConfigError
from .commands import EXIT_RUN_FAILED

FILES = ("wrench.csv", "wrench-last-cycle.csv", "wrench-last-cycle.png")
MOTOR_FILES = ("wings.csv", "wings-last-cycle.csv")
COLUMNS = ("Fx", "Fy", "Fz", "Mx", "My", "Mz")
WING_COLUMNS = ("amplitude_left", "amplitude_right", "bias_left", "bias_right",
                "rotation_left", "rotation_right")
ANGLE_COLUMNS = ("stroke_left", "rotation_left", "stroke_right", "rotation_right")
#: --cycles and --settle at most: 5 min of wingbeats at 34 Hz, about a minute of the motor's
#: integration (the prescribed drive's wingbeats are all alike on a fixed body).
MAX_CYCLES = 10_000
MOTOR_STEPS = 4000          # Runge-Kutta steps a wingbeat (dynamics.tethered_dynamic)
#: The options of one drive only, with their defaults (None: required by that drive).
DRIVE_OPTIONS = {
    "prescribed": {"amplitude": None, "pitch_amplitude": None, "rotation_sharpness": None,
                   "bias": 0.0, "differential": 0.0, "rotation_phase": 0.0},
    "motor": {"voltage": None, "voltage_bias": 0.0, "voltage_differential": 0.0,
              "settle": 20},
}
def _number(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be finite: {text!r}")
    return value


def _positive(text):
    value = _number(text)
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be positive: {text!r}")
    return value


def _split(text):
    value = _number(text)
    if not abs(value) < 0.5:
        raise argparse.ArgumentTypeError(f"must lie in (-0.5, 0.5): {text!r}")
    return value


def _sharpness(text):
    value = _positive(text)
    if value > 50:
        raise argparse.ArgumentTypeError(f"must be at most 50: {text!r}")
    return value




def add_parser(sub, whole_number):
    """Register ``tethered`` on the sub-parsers ``sub`` of the ``fwmav`` parser."""
    p = sub.add_parser("tethered", help="flap a vehicle's wings on a fixed body; write the "
                                        "wingbeat-mean and instantaneous wrench")
    p.add_argument("vehicle", help="shipped vehicle name or path to a vehicle TOML file with a "
                                   "[vehicle.flapping] table (e.g. flapping-hummingbird)")
    p.add_argument("--drive", choices=tuple(DRIVE_OPTIONS), default="prescribed",
                   help="prescribed: the stroke and rotation follow --amplitude, "
                        "--pitch-amplitude, --rotation-sharpness (default); motor: the "
                        "vehicle's motor drives each stroke with --voltage through its spring "
                        "(needs [vehicle.flapping.actuator]), the rotation is passive between "
                        "its stops. An option of the other drive is refused")
    k = p.add_argument_group("prescribed drive")
    k.add_argument("--amplitude", type=_positive, metavar="DEG",
                   help="peak-to-peak stroke amplitude, mean of the two wings (required)")
    k.add_argument("--pitch-amplitude", type=_positive, metavar="DEG",
                   help="amplitude of the wing rotation (psi_m), from the vertical (required)")
    k.add_argument("--rotation-sharpness", type=_sharpness, metavar="C",
                   help="C of psi = psi_m tanh(C sin theta)/tanh C: small sinusoidal, large "
                        "a square wave (at most 50; required)")
    k.add_argument("--bias", type=_number, metavar="DEG",
                   help="mean stroke angle, > 0 forward: pitches up (default 0)")
    k.add_argument("--differential", type=_number, metavar="DEG",
                   help="left minus right amplitude: > 0 rolls right (default 0)")
    k.add_argument("--rotation-phase", type=_number, metavar="DEG",
                   help="> 0: the wing rotates ahead of the stroke reversal (default 0)")
    m = p.add_argument_group("motor drive (V = V0 + V_a cos theta on each wing's motor)")
    m.add_argument("--voltage", type=_positive, metavar="V",
                   help="V_a, the voltage amplitude, mean of the two wings (required)")
    m.add_argument("--voltage-bias", type=_number, metavar="V",
                   help="V0, the same on both wings, > 0 shifts the stroke forward: pitches "
                        "up (default 0)")
    m.add_argument("--voltage-differential", type=_number, metavar="V",
                   help="left minus right V_a: > 0 rolls right (default 0)")
    m.add_argument("--settle", type=whole_number(0, MAX_CYCLES), metavar="N",
                   help="wingbeats from rest run first and not written (default 20: from 7 "
                        "V up at the hummingbird's 34 Hz the written means are then periodic "
                        "to 1e-12; at lower voltages the passive rotation or the mean stroke "
                        "may never settle, which the rows and the printed spread show); 0 "
                        f"writes the start from rest; at most {MAX_CYCLES}")
    p.add_argument("--split-cycle", type=_split, default=0.0, metavar="S",
                   help="the right wing takes 0.5 + S of the wingbeat front to back, the left "
                        "0.5 - S (with --drive motor: its voltage's cycle): > 0 yaws right "
                        "(default 0)")
    p.add_argument("--frequency", type=_positive, default=None, metavar="HZ",
                   help="wingbeat frequency (default: the vehicle's)")
    p.add_argument("--cycles", type=whole_number(1, MAX_CYCLES), default=10, metavar="N",
                   help=f"wingbeats written (default 10, at most {MAX_CYCLES}; with --drive "
                        f"motor, after the --settle ones)")
    from . import directory_name
    p.add_argument("--out", required=True, metavar="DIR", type=directory_name,
                   help="output directory, replaced whole")
    p.set_defaults(func=cmd_tethered)
    return p


def _flag(name):
    return "--" + name.replace("_", "-")


def _drive_options(args):
    """Refuse the options of the other drive and a missing required one; fill the defaults."""
    other = [n for d, names in DRIVE_OPTIONS.items() if d != args.drive for n in names
             if getattr(args, n) is not None]
    if other:
        raise ConfigError(f"{', '.join(map(_flag, other))}: not an option of --drive "
                          f"{args.drive} (only of the other drive)")
    own = DRIVE_OPTIONS[args.drive]
    missing = [n for n, default in own.items() if default is None and getattr(args, n) is None]
    if missing:
        raise ConfigError(f"the following arguments are required with --drive {args.drive}: "
                          f"{', '.join(map(_flag, missing))}")
    for n, default in own.items():
        if getattr(args, n) is None:
            setattr(args, n, default)


def _check(table, args):
    """The commands in rad, or ConfigError if the stroke or rotation leaves its limits."""
    rad = {k: math.radians(getattr(args, k)) for k in ("amplitude", "pitch_amplitude", "bias",
                                                       "differential", "rotation_phase")}
    widest = rad["amplitude"] + 0.5 * abs(rad["differential"])
    if rad["amplitude"] - 0.5 * abs(rad["differential"]) <= 0:
        raise ConfigError(f"--differential {args.differential:g} leaves one wing with no "
                          f"stroke (its amplitude is amplitude - |differential|/2)")
    reach = abs(rad["bias"]) + 0.5 * widest
    if reach > table.stroke_limit * (1 + 1e-12):
        raise ConfigError(
            f"the stroke reaches {math.degrees(reach):.2f} deg (|bias| + half the larger "
            f"amplitude), beyond the vehicle's stroke limit "
            f"{math.degrees(table.stroke_limit):.2f} deg")
    if rad["pitch_amplitude"] > table.rotation_limit * (1 + 1e-12):
        raise ConfigError(f"--pitch-amplitude {args.pitch_amplitude:g} deg is beyond the "
                          f"rotation stops at {math.degrees(table.rotation_limit):.2f} deg")
    return rad


def _write_csv(path, header, rows):
    lines = [",".join(header)]
    lines += [",".join(f"{v:.17g}" if isinstance(v, float) else str(v) for v in row)
              for row in rows]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


def _check_motor(vehicle, args):
    """ConfigError if the vehicle has no actuator, ``--voltage-differential`` leaves a wing
    without its cosine drive, or the wingbeat is too slow for the fixed Runge–Kutta steps to
    follow the rotation's stops."""
    import numpy as np

    from ..vehicle.flapping.dynamics import A_STOP_K, pack_actuator
    from ..vehicle.flapping.layout import pack_geometry
    from ..vehicle.flapping.multibody import assemble
    act = pack_actuator(vehicle)
    frequency = vehicle.flapping.wingbeat_frequency if args.frequency is None else args.frequency
    m_sys, h = np.empty((10, 10)), np.empty(10)
    assemble(np.zeros(3), np.zeros(8), pack_geometry(vehicle), m_sys, h)
    ring = math.sqrt(act[A_STOP_K] / m_sys[7, 7])          # rad/s, the wing on its stop
    lowest = ring / (2.0 * MOTOR_STEPS)                 # RK4 wants h ω below about 2.8
    if frequency < lowest:
        raise ConfigError(f"--frequency {frequency:g}: a wingbeat's {MOTOR_STEPS} Runge-Kutta "
                          f"steps are {1 / (frequency * MOTOR_STEPS):.3g} s each, too long for "
                          f"the rotation's stops, which ring at {ring / (2 * math.pi):.0f} Hz; "
                          f"give at least {lowest:.2g} Hz")
    if args.voltage - 0.5 * abs(args.voltage_differential) <= 0:
        raise ConfigError(f"--voltage-differential {args.voltage_differential:g} leaves one "
                          f"wing with no drive (its amplitude is voltage - "
                          f"|voltage-differential|/2)")


def _figure(record, path):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    rows = 2 if record.angles is None else 3
    figure = Figure(figsize=(8, 3 * rows), layout="constrained")
    FigureCanvasAgg(figure)
    phase = (record.t - record.t[0]) * record.frequency
    panels = figure.subplots(rows, 1, sharex=True)
    for panel, cols, unit in ((panels[0], range(3), "N"), (panels[1], range(3, 6), "N m")):
        for k in cols:
            line, = panel.plot(phase, record.wrench[:, k], label=COLUMNS[k])
            panel.axhline(record.means[-1, k], color=line.get_color(), lw=0.8, ls="--")
        panel.set_ylabel(f"{'force' if unit == 'N' else 'torque'} ({unit})")
    if record.angles is not None:
        for k, name in enumerate(ANGLE_COLUMNS):
            panels[2].plot(phase, record.angles[:, k], label=name.replace("_", " "),
                           ls="-" if k < 2 else ":")
        panels[2].set_ylabel("stroke (> 0 forward),\nrotation (deg)")
    for panel in panels:
        panel.grid(alpha=0.3)
        panel.legend(loc="upper right", ncols=4, fontsize="small")
    panels[-1].set_xlabel("time in the last wingbeat (wingbeats); dashed: its mean")
    panels[0].set_title(f"tethered wrench, {record.drive} drive; body frame (x forward, y "
                        f"right, z down), about the centre of mass", fontsize="medium")
    figure.savefig(path, format="png", dpi=100, pil_kwargs={"compress_level": 1})


@dataclass(frozen=True)
class _Record:
    """What a tethered run writes: the wingbeats ``cycles`` and their ``means``, the last
    wingbeat at ``t``, and with the motor drive the wings' angles (deg)."""
    drive: str
    frequency: float
    cycles: list
    means: object                         # ndarray (cycles, 6)
    t: object                             # ndarray (samples,)
    wrench: object                        # ndarray (samples, 6)
    wings: object = None                  # ndarray (cycles, 6): WING_COLUMNS
    angles: object = None                 # ndarray (samples, 4): ANGLE_COLUMNS


def _prescribed(args, vehicle, rad, frequency):
    from ..vehicle.flapping.tethered import tethered
    result = tethered(vehicle, rad["amplitude"], rad["pitch_amplitude"],
                      args.rotation_sharpness, bias=rad["bias"],
                      differential=rad["differential"], split_cycle=args.split_cycle,
                      phase=rad["rotation_phase"], frequency=frequency, cycles=args.cycles)
    parameters = {"amplitude_deg": args.amplitude, "pitch_amplitude_deg": args.pitch_amplitude,
                  "rotation_sharpness": args.rotation_sharpness, "bias_deg": args.bias,
                  "differential_deg": args.differential, "split_cycle": args.split_cycle,
                  "rotation_phase_deg": args.rotation_phase}
    return parameters, _Record("prescribed", frequency, list(range(args.cycles)),
                               result.means, result.t, result.wrench)


def _motor(args, vehicle, frequency):
    import numpy as np
    from ..vehicle.flapping.dynamics import tethered_dynamic
    result = tethered_dynamic(vehicle, args.voltage, differential=args.voltage_differential,
                              bias=args.voltage_bias, split_cycle=args.split_cycle,
                              frequency=frequency, cycles=args.settle + args.cycles,
                              steps=MOTOR_STEPS, record=args.cycles)
    wings = np.degrees(np.hstack([result.amplitudes, result.biases, result.rotations]))
    every = slice(None, None, MOTOR_STEPS // 400)
    angles = np.degrees(result.state[every][:, [0, 2, 4, 6]])
    parameters = {"voltage_v": args.voltage, "voltage_bias_v": args.voltage_bias,
                  "voltage_differential_v": args.voltage_differential,
                  "split_cycle": args.split_cycle, "settle": args.settle,
                  "steps_per_wingbeat": MOTOR_STEPS}
    return parameters, _Record("motor", frequency,
                               list(range(args.settle, args.settle + args.cycles)),
                               result.means, result.t[every], result.wrench[every], wings,
                               angles)


def _motor_summary(record, table):
    """The wings' motion in the last wingbeat and the spread of the written wingbeats' thrust
    (how settled they are), one clause; and a warning if the stroke left the vehicle's stroke
    limits in any of them."""
    import numpy as np
    w = record.wings[-1]
    thrust = -record.means[:, 2]
    spread = np.ptp(thrust)
    text = (f"stroke {w[0]:.4g}/{w[1]:.4g} deg peak to peak (left/right), rotation "
            f"{w[4]:.4g}/{w[5]:.4g} deg; the wingbeats' thrust spans {spread:.1g} N")
    if thrust.mean() != 0:
        text += f", {spread / abs(thrust.mean()):.1g} of its mean"
    reach = np.degrees(table.stroke_limit)
    widest = (np.abs(record.wings[:, 2:4]) + 0.5 * record.wings[:, 0:2]).max()   # max |phi|
    warning = None
    if widest > reach:
        warning = (f"the stroke reaches {widest:.2f} deg, beyond the vehicle's stroke limit "
                   f"{reach:.2f} deg (the motor-driven stroke has no stop)")
    return text, warning


def cmd_tethered(args):
    from ..output import check_target, run_directory
    from ..vehicle.flapping.layout import flapping_table
    from ..vehicle.model import load_vehicle
    vehicle = load_vehicle(args.vehicle)
    table = flapping_table(vehicle)
    _drive_options(args)
    frequency = table.wingbeat_frequency if args.frequency is None else args.frequency
    rad = _check(table, args) if args.drive == "prescribed" else _check_motor(vehicle, args)
    check_target(args.out)
    t0 = time.perf_counter()
    if args.drive == "motor":
        parameters, record = _motor(args, vehicle, frequency)
        files = FILES + MOTOR_FILES
    else:
        parameters, record = _prescribed(args, vehicle, rad, frequency)
        files = FILES
    if not all(map(math.isfinite, (*record.means.ravel(), *record.wrench.ravel()))):
        print(f"fwmav: error: {vehicle.name} tethered: the wings' motion became non-finite "
              f"(the integration diverged; at {args.voltage:g} V the drive is far beyond "
              f"what the model was made for); nothing written" if args.drive == "motor" else
              f"fwmav: error: {vehicle.name} tethered: the wrench became non-finite; "
              f"nothing written", file=sys.stderr)
        return EXIT_RUN_FAILED
    manifest = {"command": "tethered", "vehicle": vehicle.name, "drive": args.drive,
                "parameters": {**parameters, "frequency_hz": frequency,
                               "cycles": args.cycles},
                "frame": "body: x forward, y right, z down; torques about the centre of mass"}
    extra, warning = _motor_summary(record, table) if record.wings is not None else ("", None)
    if warning:
        manifest["warning"] = warning
    with run_directory(args.out, manifest) as tmp:
        _write_csv(tmp / FILES[0], ("cycle", *COLUMNS),
                   [(k, *map(float, row)) for k, row in zip(record.cycles, record.means)])
        _write_csv(tmp / FILES[1], ("t", *COLUMNS),
                   [(float(t), *map(float, row)) for t, row in zip(record.t, record.wrench)])
        _figure(record, tmp / FILES[2])
        if record.wings is not None:
            _write_csv(tmp / MOTOR_FILES[0], ("cycle", *WING_COLUMNS),
                       [(k, *map(float, row)) for k, row in zip(record.cycles, record.wings)])
            _write_csv(tmp / MOTOR_FILES[1], ("t", *ANGLE_COLUMNS),
                       [(float(t), *map(float, row)) for t, row in zip(record.t,
                                                                        record.angles)])
    mean = record.means.mean(0)
    drive, settled = "", ""
    if args.drive == "motor":
        drive, settled = f"motor at {args.voltage:g} V, ", f" after {args.settle} from rest"
    print(f"{vehicle.name} tethered, {drive}{args.cycles} wingbeats at {frequency:g} Hz"
          f"{settled}: mean "
          f"thrust {-mean[2]:.5g} N (weight {vehicle.mass * vehicle.gravity:.5g} N), torque "
          f"({mean[3]:.3g}, {mean[4]:.3g}, {mean[5]:.3g}) N m{'; ' + extra if extra else ''} "
          f"({time.perf_counter() - t0:.1f} s); wrote {args.out}/{', '.join(files)}")
    if warning:
        print(f"fwmav: warning: {warning}", file=sys.stderr)
    return 0
