"""Fly the flapping scenarios on the beating wings and on their wingbeat mean; overlay the two.

    python examples/flapping/overlay.py [SCENARIO ...] [--out FIGURE.png]

With no scenario, every shipped scenario on the prescribed flapping wings. Writes the figure of
docs/flapping-results.md (position, yaw and roll against the reference, on both plants, one
column per scenario) and prints, as the rows of a Markdown table, the rms and largest errors
over [5 s, end] of each run.
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from fwmav import simulate  # noqa: E402
from fwmav.scenarios.model import load_scenario, shipped_scenarios  # noqa: E402

PLANTS = (("flapping", "beating wings"), ("flapping-averaged", "wingbeat mean"))
AXES = ("x", "y", "z", "yaw", "roll")
TABLE = ("x", "y", "z", "roll", "pitch", "yaw")
SETTLED = 5.0       # s: the errors are measured from here to the end


def flapping_scenarios():
    """The shipped scenarios that fly the prescribed flapping wings in closed loop (the
    motor-driven wings of ``flapping-motor-hover`` have no averaged counterpart, and
    ``flapping-vacuum`` flies open loop, for less than the settling time)."""
    out = []
    for name in shipped_scenarios():
        scenario = load_scenario(name)
        if scenario.plant_model in dict(PLANTS) and scenario.duration > SETTLED:
            out.append(name)
    return out


def errors(run, axis):
    """The rms and the largest error of ``axis`` over [SETTLED, end]."""
    e = np.asarray(run[f"e_{axis}"])[run.t >= SETTLED]
    return float(np.sqrt(np.mean(e ** 2))), float(np.max(np.abs(e)))


def table_row(name, plant, run):
    """One Markdown row: rms and largest error of each axis."""
    if run.status != 0:
        return f"| {name} | {plant} | {run.message} |"
    return f"| {name} | {plant} | " + " | ".join(
        "{:.2g}, {:.2g}".format(*errors(run, a)) for a in TABLE) + " |"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenarios", nargs="*", help="default: every shipped scenario on the "
                                                 "prescribed flapping wings")
    ap.add_argument("--out", default="flapping-overlay.png")
    args = ap.parse_args(argv)
    names = args.scenarios or flapping_scenarios()
    for name in names:
        if load_scenario(name).plant_model not in dict(PLANTS):
            ap.error(f"{name} does not fly the prescribed flapping wings "
                     f"({' or '.join(dict(PLANTS))}), so it has no averaged counterpart")
    runs = {(name, plant): simulate(load_scenario(name, {"plant.model": plant}))
            for name in names for plant, _ in PLANTS}
    fig, axes = plt.subplots(len(AXES), len(names), figsize=(4.2 * len(names) + 1, 10),
                             sharex="col", squeeze=False)
    for col, name in enumerate(names):
        first = runs[name, PLANTS[0][0]]
        for ax, axis in zip(axes[:, col], AXES):
            ax.plot(first.t, first[f"{axis}_ref"], "k:", lw=1, label="reference")
            for (plant, label), style in zip(PLANTS, ("-", "--")):
                ax.plot(runs[name, plant].t, runs[name, plant][axis], style, lw=1, label=label)
            if col == 0:
                ax.set_ylabel(f"{axis} ({'m' if axis in 'xyz' else 'rad'})")
        axes[0, col].set_title(name, fontsize=10)
        axes[-1, col].set_xlabel("t (s)")
    axes[0, 0].legend(loc="upper right", fontsize=8)
    fig.suptitle("The paper's controllers on the beating wings and on their wingbeat mean")
    fig.tight_layout()
    fig.savefig(args.out, dpi=80)
    print(f"errors over [{SETTLED:g} s, end], rms and largest (m, rad):")
    print("| scenario | plant | " + " | ".join(TABLE) + " |")
    print("|---|---|" + "---|" * len(TABLE))
    for name in names:
        for plant, _ in PLANTS:
            print(table_row(name, plant, runs[name, plant]))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
