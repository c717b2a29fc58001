"""The LQR-at-hover controller (lqr_hover.py) beside the paper's four: table and figures.

Run from the repository root:

    python examples/custom_controller/compare.py                  # simulate, then table + figures
    python examples/custom_controller/compare.py --no-simulate    # reuse the runs in --runs
    python examples/custom_controller/compare.py --vehicle unit --no-figures

It runs ``fwmav simulate SCENARIO --vehicle V --out RUNS/V/NAME [--param ...]`` for the
paper's four scenarios and for examples/custom_controller/lqr-hover.toml (paper-model-based
with the attitude controller replaced), twice: with its own weights, and with Q_integral
set so that K_i equals the low-frequency gain of the paper's model-based loop on this
vehicle, K (P + K_1 K_2) / I_ii (docs/new-controller.md). It prints the table of
docs/new-controller.md from their metrics.csv (window [5, 20] s) and timeseries.csv (u at
t = 0), and writes docs/new-controller-errors.png (attitude error and torque: transient
and window) and docs/new-controller-estimate.png (disturbance estimate error). The
transient panels come from short runs with fine output steps, made here with
fwmav.simulate.
"""
import argparse
import csv
import shlex
import subprocess
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
DOCS = HERE.parent.parent / "docs"
LQR = str(HERE / "lqr-hover.toml")
ATT, POS = ("roll", "pitch", "yaw"), ("x", "y", "z")
#: The short runs of the transient panels: (duration, output step), s; joined at 1e-4 s.
TRANSIENT = ((1e-4, 1e-8), (0.02, 1e-5))
STYLE = {"pd (81)": ("C0", "-"), "model-based (18)": ("C1", "-"),
         "nn-full-state (24)": ("C2", "--"), "nn-output-feedback (46)": ("C3", ":"),
         "lqr-hover": ("k", "-"), "lqr-hover, K_i matched": ("0.55", "--")}


def matched_q_integral(vehicle):
    """Q_ξ,i = R (K (P + K_1 K_2) / I_ii)²: K_i equal to the model-based loop's
    low-frequency gain on ``vehicle`` (gains of paper-model-based, R of lqr-hover.toml)."""
    from fwmav.scenarios.model import load_scenario
    from fwmav.schema import vector
    from fwmav.vehicle.model import load_vehicle
    g = load_scenario("paper-model-based").attitude_gains
    k_eq = np.diag(g["observer_gain"] * (g["e1_weight"] + g["K1"] @ g["K2"]))
    k_eq = k_eq / np.diag(load_vehicle(vehicle).inertia)
    r = vector(load_scenario(LQR).attitude.R)
    return [float(v) for v in r * k_eq ** 2]


def runs_list(vehicle):
    """(label, scenario, overrides, directory name) of the compared runs."""
    q = matched_q_integral(vehicle)
    return [("pd (81)", "paper-pd", {}, "paper-pd"),
            ("model-based (18)", "paper-model-based", {}, "paper-model-based"),
            ("nn-full-state (24)", "paper-nn-full-state", {}, "paper-nn-full-state"),
            ("nn-output-feedback (46)", "paper-nn-output-feedback", {},
             "paper-nn-output-feedback"),
            ("lqr-hover", LQR, {}, "lqr-hover"),
            ("lqr-hover, K_i matched", LQR, {"attitude.Q_integral": q}, "lqr-hover-matched")]


def toml(value):
    return "[" + ", ".join(f"{v:.4g}" for v in value) + "]" if isinstance(value, list) else repr(value)


def simulate_all(runs, vehicle):
    for _, scenario, params, name in runs_list(vehicle):
        cmd = [sys.executable, "-m", "fwmav.cli", "simulate", scenario, "--vehicle", vehicle,
               "--out", str(runs / name)]
        for key, value in params.items():
            cmd += ["--param", f"{key}={toml(value)}"]
        print("$", shlex.join(cmd), flush=True)
        if subprocess.run(cmd).returncode:
            print("  (exit status non-zero: the run failed; its metrics are NaN)")


def metrics(run):
    with open(run / "metrics.csv", newline="") as f:
        rows = {r["axis"]: r for r in csv.DictReader(f)}
    get = lambda axis, key: float(rows[axis][key] or "nan")       # noqa: E731
    return {"status": rows["roll"]["status"],
            "rms": [get(a, "rms_error") for a in ATT],
            "max": max(get(a, "max_error") for a in ATT),
            "u_rms": [get(a, "rms_input") for a in ATT],
            "pos_rms": max(get(a, "rms_error") for a in POS)}


def timeseries(run):
    from fwmav.engine.result import SimulationResult
    return SimulationResult.from_csv(run / "timeseries.csv")


def table(runs, vehicle):
    lines = ["| controller | status | attitude rms error roll / pitch / yaw, rad | "
             "attitude max error, rad | rms torque roll / pitch / yaw, N m | "
             "position rms error, m | ‖u(0)‖, N m |",
             "|---|---|---|---|---|---|---|"]
    for label, _, _, name in runs_list(vehicle):
        m, r = metrics(runs / name), timeseries(runs / name)
        u0 = np.linalg.norm([r[f"u_{a}"][0] for a in ATT])
        lines.append(f"| {label} | {m['status']} | {' / '.join(f'{v:.3g}' for v in m['rms'])} | "
                     f"{m['max']:.3g} | {' / '.join(f'{v:.5g}' for v in m['u_rms'])} | "
                     f"{m['pos_rms']:.3g} | {u0:.3g} |")
    return "\n".join(lines)


def norm(result, prefix):
    return np.sqrt(sum(result[f"{prefix}{a}"] ** 2 for a in ATT))


def transient(scenario, params, vehicle):
    """``(t, ‖e_r1‖, ‖u_r‖)`` over the first 20 ms, from two runs with fine output steps."""
    import fwmav
    from fwmav.scenarios.model import load_scenario
    parts = []
    for duration, step in TRANSIENT:
        s = load_scenario(scenario, {**params, "scenario.output_step": step})
        r = fwmav.simulate(s, vehicle, duration=duration)
        keep = r.t > (parts[-1][0][-1] if parts else -1.0)
        parts.append((r.t[keep], norm(r, "e_")[keep], norm(r, "u_")[keep]))
    return tuple(np.concatenate(p) for p in zip(*parts))


def figures(runs, vehicle):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 3, figsize=(13, 4.2), constrained_layout=True)
    for label, scenario, params, name in runs_list(vehicle):
        (c, ls), r = STYLE[label], timeseries(runs / name)
        t, e, u = transient(scenario, params, vehicle)
        ax[0].loglog(t[1:], e[1:], color=c, ls=ls, label=label)
        ax[1].loglog(t[1:], u[1:], color=c, ls=ls)
        ax[1].plot([t[1]], [u[0]], "o", color=c, ms=4)
        w = r.t >= 5.0
        ax[2].semilogy(r.t[w], norm(r, "e_")[w], color=c, ls=ls, lw=0.9)
    ax[0].set(xlabel="t, s (log)", ylabel="‖e_r1‖, rad", title="(a) attitude error, first 20 ms")
    ax[1].set(xlabel="t, s (log)", ylabel="‖u_r‖, N m",
              title="(b) torque, first 20 ms (dots: at t = 0)")
    ax[2].set(xlabel="t, s", ylabel="‖e_r1‖, rad", title="(c) attitude error, window [5, 20] s")
    ax[0].legend(fontsize=8)
    for a in ax:
        a.grid(True, which="both", alpha=0.3)
    fig.savefig(DOCS / "new-controller-errors.png", dpi=110)

    fig, ax = plt.subplots(figsize=(7, 3.6), constrained_layout=True)
    for label, _, _, name in runs_list(vehicle)[1:]:          # the PD has no estimate
        r, (c, ls) = timeseries(runs / name), STYLE[label]
        w = r.t >= 5.0
        d = np.sqrt(sum((r[f"d_{a}"] - r[f"d_hat_{a}"]) ** 2 for a in ATT))
        ax.semilogy(r.t[w], d[w], color=c, ls=ls, lw=0.9, label=label)
    ax.set(xlabel="t, s", ylabel="‖D_r − D̂_r‖, N m",
           title="disturbance estimate error (lqr-hover: D̂ = M̂_r Î⁻¹ τ_I)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    fig.savefig(DOCS / "new-controller-estimate.png", dpi=110)
    print("wrote", DOCS / "new-controller-errors.png", "and", DOCS / "new-controller-estimate.png")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", default="out/new-controller", help="directory of the runs")
    ap.add_argument("--vehicle", default="hummingbird-robot")
    ap.add_argument("--no-simulate", action="store_true", help="reuse the runs in --runs")
    ap.add_argument("--no-figures", action="store_true")
    args = ap.parse_args(argv)
    runs = Path(args.runs) / args.vehicle
    if not args.no_simulate:
        simulate_all(runs, args.vehicle)
    print(table(runs, args.vehicle))
    if not args.no_figures:
        figures(runs, args.vehicle)


if __name__ == "__main__":
    sys.exit(main())
