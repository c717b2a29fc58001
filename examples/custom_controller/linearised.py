"""The five attitude controllers of docs/new-controller.md, linearised at hover with
fwmav.control: their poles, and the error their linear loops predict beside their runs.

Run from the repository root (needs python-control: pip install -e '.[control]'):

    python examples/custom_controller/linearised.py                    # hummingbird-robot
    python examples/custom_controller/linearised.py --vehicle unit
    python examples/custom_controller/linearised.py --runs out/new-controller

Each scenario's closed loop (plant, observers, network weights, the LQR's integral state,
the position loop) is linearised at hover, ``fwmav.control.linearize(scenario, vehicle)``.
Its attitude block gives the slowest and the fastest attitude poles. The disturbance (80),
``D_i = 10 sin t`` on the three axes at once, then leaves the roll error

    e_roll(t) ≈ Im(Σ_k G_{e_roll, d_k}(j) · 10 e^{jt}),   amplitude |Σ_k G_{e_roll, d_k}(j)| · 10

The table sets it beside the largest |e_roll| over [5, 20] s of two runs: with the
scenario's reference held at zero (simulated here, 20 s each: the loop the linearisation
describes), and with the reference (78)-(79), from the runs of compare.py (their
metrics.csv in ``--runs``, if they are there).
"""
import argparse
import csv
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
RUNS = (("pd (81)", "paper-pd", "paper-pd"),
        ("model-based (18)", "paper-model-based", "paper-model-based"),
        ("nn-full-state (24)", "paper-nn-full-state", "paper-nn-full-state"),
        ("nn-output-feedback (46)", "paper-nn-output-feedback", "paper-nn-output-feedback"),
        ("lqr-hover", str(HERE / "lqr-hover.toml"), "lqr-hover"))
POSITION = ("x", "y", "z", "vx", "vy", "vz")
DISTURBANCE = 10.0, 1.0          # amplitude (N m) and frequency (rad/s) of (80)


def attitude_poles(sys):
    """Eigenvalues of the attitude block: the rigid body's attitude states and the
    attitude controller's (the position loop does not feed back into them at hover)."""
    names = list(sys.state_labels)
    keep = [i for i, n in enumerate(names) if n not in POSITION and not n.startswith("position.")]
    return np.linalg.eigvals(sys.A[np.ix_(keep, keep)])


def predicted_amplitude(sys):
    """Amplitude of ``e_roll`` under (80) on the three attitude axes, from the linear loop."""
    g = sys(1j * DISTURBANCE[1])                      # (outputs, inputs) at s = j ω
    out = list(sys.output_labels).index("e_roll")
    ins = [list(sys.input_labels).index(f"d_{a}") for a in ("roll", "pitch", "yaw")]
    return abs(np.sum(g[out, ins])) * DISTURBANCE[0]


def held_reference_error(scenario, vehicle):
    """The largest |e_roll| over [5, 20] s of the scenario with its references held at 0."""
    import fwmav
    from fwmav.scenarios.model import load_scenario
    held = load_scenario(scenario, {"reference.attitude.amplitude": 0.0,
                                    "reference.position.amplitude": 0.0})
    result = fwmav.simulate(held, vehicle)
    return float(np.max(np.abs(result["e_roll"][result.t >= 5.0])))


def pole(value):
    """``-5.9e+04 ± 6e+04j`` or ``-500``."""
    value = complex(value)
    imaginary = abs(value.imag) > 1e-9 * abs(value)
    return f"{value.real:.3g}" + (f" ± {abs(value.imag):.3g}j" if imaginary else "")


def simulated_error(runs, name):
    """The largest |e_roll| over [5, 20] s in compare.py's run, or None."""
    path = runs / name / "metrics.csv"
    if not path.exists():
        return None
    with open(path, newline="") as f:
        row = next(r for r in csv.DictReader(f) if r["axis"] == "roll")
    return float(row["max_error"] or "nan")


def table(vehicle, runs):
    import fwmav.control as fc
    lines = ["| controller | states | slowest attitude pole, 1/s | fastest, 1/s | "
             "predicted amplitude of e_roll, rad | simulated, reference held | "
             "simulated, with reference |",
             "|---|---|---|---|---|---|---|"]
    for label, scenario, name in RUNS:
        sys = fc.linearize(scenario, vehicle)
        poles = attitude_poles(sys)
        slow, fast = poles[np.argmax(poles.real)], poles[np.argmax(np.abs(poles))]
        simulated = simulated_error(runs, name)
        lines.append(f"| {label} | {sys.nstates} | {pole(slow)} | {pole(fast)} | "
                     f"{predicted_amplitude(sys):.3g} | "
                     f"{held_reference_error(scenario, vehicle):.3g} | "
                     f"{'—' if simulated is None else f'{simulated:.3g}'} |")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--vehicle", default="hummingbird-robot")
    ap.add_argument("--runs", default="out/new-controller",
                    help="where compare.py wrote its runs (for the simulated column)")
    args = ap.parse_args(argv)
    print(table(args.vehicle, Path(args.runs) / args.vehicle))


if __name__ == "__main__":
    sys.exit(main())
