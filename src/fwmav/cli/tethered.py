"""``fwmav tethered``: flap a vehicle's wings on a fixed body and write the wrench.

Writes into ``--out DIR`` (:mod:`fwmav.output`: complete or absent, with ``run.json``):

- ``wrench.csv``: one row per wingbeat, ``cycle, Fx, Fy, Fz, Mx, My, Mz``, the wingbeat means
  (N, N m; body frame x forward, y right, z down; about the centre of mass);
- ``wrench-last-cycle.csv``: ``t, Fx, ..., Mz`` at instants of the last wingbeat;
- ``wrench-last-cycle.png``: a figure of it.
"""
import argparse
import math
import time

from ..errors import ConfigError

FILES = ("wrench.csv", "wrench-last-cycle.csv", "wrench-last-cycle.png")
COLUMNS = ("Fx", "Fy", "Fz", "Mx", "My", "Mz")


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


def add_parser(sub, positive_int):
    """Register ``tethered`` on the sub-parsers ``sub`` of the ``fwmav`` parser."""
    p = sub.add_parser("tethered", help="flap a vehicle's wings on a fixed body; write the "
                                        "wingbeat-mean and instantaneous wrench")
    p.add_argument("vehicle", help="shipped vehicle name or path to a vehicle TOML file with a "
                                   "[vehicle.flapping] table (e.g. flapping-hummingbird)")
    p.add_argument("--amplitude", type=_positive, required=True, metavar="DEG",
                   help="peak-to-peak stroke amplitude, mean of the two wings")
    p.add_argument("--pitch-amplitude", type=_positive, required=True, metavar="DEG",
                   help="amplitude of the wing rotation (psi_m), from the vertical")
    p.add_argument("--rotation-sharpness", type=_sharpness, required=True, metavar="C",
                   help="C of psi = psi_m tanh(C sin theta)/tanh C: small sinusoidal, large "
                        "a square wave (at most 50)")
    p.add_argument("--bias", type=_number, default=0.0, metavar="DEG",
                   help="mean stroke angle, > 0 forward: pitches up (default 0)")
    p.add_argument("--differential", type=_number, default=0.0, metavar="DEG",
                   help="left minus right amplitude: > 0 rolls right (default 0)")
    p.add_argument("--split-cycle", type=_split, default=0.0, metavar="S",
                   help="the right wing takes 0.5 + S of the wingbeat front to back, the left "
                        "0.5 - S: > 0 yaws right (default 0)")
    p.add_argument("--rotation-phase", type=_number, default=0.0, metavar="DEG",
                   help="> 0: the wing rotates ahead of the stroke reversal (default 0)")
    p.add_argument("--frequency", type=_positive, default=None, metavar="HZ",
                   help="wingbeat frequency (default: the vehicle's)")
    p.add_argument("--cycles", type=positive_int, default=10, metavar="N",
                   help="wingbeats (default 10)")
    p.add_argument("--out", required=True, metavar="DIR", help="output directory, replaced "
                                                              "whole")
    p.set_defaults(func=cmd_tethered)
    return p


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


def _figure(result, frequency, path):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    figure = Figure(figsize=(8, 6), layout="constrained")
    FigureCanvasAgg(figure)
    phase = (result.t - result.t[0]) * frequency
    panels = figure.subplots(2, 1, sharex=True)
    for panel, cols, unit in ((panels[0], range(3), "N"), (panels[1], range(3, 6), "N m")):
        for k in cols:
            line, = panel.plot(phase, result.wrench[:, k], label=COLUMNS[k])
            panel.axhline(result.means[-1, k], color=line.get_color(), lw=0.8, ls="--")
        panel.set_ylabel(f"{'force' if unit == 'N' else 'torque'} ({unit})")
        panel.grid(alpha=0.3)
        panel.legend(loc="upper right", ncols=3, fontsize="small")
    panels[1].set_xlabel("time in the last wingbeat (wingbeats); dashed: its mean")
    panels[0].set_title("tethered wrench, body frame (x forward, y right, z down), "
                        "about the centre of mass")
    figure.savefig(path, format="png", dpi=100, pil_kwargs={"compress_level": 1})


def cmd_tethered(args):
    from ..output import check_target, run_directory
    from ..vehicle.flapping.layout import flapping_table
    from ..vehicle.model import load_vehicle
    vehicle = load_vehicle(args.vehicle)
    table = flapping_table(vehicle)
    rad = _check(table, args)
    check_target(args.out)
    frequency = table.wingbeat_frequency if args.frequency is None else args.frequency
    from ..vehicle.flapping.tethered import tethered
    t0 = time.perf_counter()
    result = tethered(vehicle, rad["amplitude"], rad["pitch_amplitude"],
                      args.rotation_sharpness, bias=rad["bias"],
                      differential=rad["differential"], split_cycle=args.split_cycle,
                      phase=rad["rotation_phase"], frequency=frequency, cycles=args.cycles)
    parameters = {"amplitude_deg": args.amplitude, "pitch_amplitude_deg": args.pitch_amplitude,
                  "rotation_sharpness": args.rotation_sharpness, "bias_deg": args.bias,
                  "differential_deg": args.differential, "split_cycle": args.split_cycle,
                  "rotation_phase_deg": args.rotation_phase, "frequency_hz": frequency,
                  "cycles": args.cycles}
    manifest = {"command": "tethered", "vehicle": vehicle.name, "parameters": parameters,
                "frame": "body: x forward, y right, z down; torques about the centre of mass"}
    with run_directory(args.out, manifest) as tmp:
        _write_csv(tmp / FILES[0], ("cycle", *COLUMNS),
                   [(k, *map(float, row)) for k, row in enumerate(result.means)])
        _write_csv(tmp / FILES[1], ("t", *COLUMNS),
                   [(float(t), *map(float, row)) for t, row in zip(result.t, result.wrench)])
        _figure(result, frequency, tmp / FILES[2])
    mean = result.means[-1]
    print(f"{vehicle.name} tethered, {args.cycles} wingbeats at {frequency:g} Hz: mean thrust "
          f"{-mean[2]:.5g} N (weight {vehicle.mass * vehicle.gravity:.5g} N), torque "
          f"({mean[3]:.3g}, {mean[4]:.3g}, {mean[5]:.3g}) N m ({time.perf_counter() - t0:.1f} "
          f"s); wrote {args.out}/{FILES[0]}, {FILES[1]}, {FILES[2]}")
    return 0
