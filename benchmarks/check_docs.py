"""Re-measure the numeric tables of the docs and compare them with what the docs print.

A checked table is preceded in its file by a marker ``<!-- measured: NAME -->``, and the
prose beside it names the command that measures it; ``NAME`` is a claim of :data:`CLAIMS`,
which measures the table's rows again. Each number printed in a row (``0.84 / 0.84 / 0.90``,
``168.1 ± 0.6``, ``1.4e-3``, ``ok 5``) is compared with the measured one at the digits it is
printed with: it has drifted when the measured value lies more than half a unit of its last
printed digit away. Prints each claim's numbers beside the measured ones; exits 1 if one has
drifted, a marked table has no claim, or a claim's table is missing. Timings are not claims
here: they stay in the benchmarks, each printing its ratio beside the one the docs quote.

Usage::

    python benchmarks/check_docs.py                  # every claim of every file
    python benchmarks/check_docs.py docs/envs.md     # the claims of one file
    python benchmarks/check_docs.py --cheap          # the claims cheap enough for the tests
"""
import argparse
import functools
import math
import re
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MARKER = re.compile(r"^\s*<!--\s*measured:\s*([\w-]+)\s*-->\s*$")      # a line of its own
NUMBER = re.compile(r"(?<![\w.])[-−]?\d+(?:\.\d+)?(?:e[-−+]?\d+)?(?![\w.])")


@dataclass(frozen=True)
class Claim:
    """A table the docs print and how to measure it: ``measure()`` returns
    ``{row: cells}``, a row named by its first ``keys`` cells (a tuple of them if more than
    one, as printed), each of the other cells measured as a list of numbers (compared at
    their printed digits) or a text (compared as it is printed)."""
    name: str
    file: str
    command: str
    measure: object
    cheap: bool = False
    keys: int = 1


def printed_numbers(cell):
    """The numbers of a table cell, each with its unit of last digit: ``[(value, unit)]``."""
    out = []
    cell = re.sub(r"(\d)j\b", r"\1", cell)         # the imaginary part of a pole
    for text in NUMBER.findall(cell.replace("\u2212", "-").replace("\u202f", "").replace(
            "\u00a0", "")):
        mantissa, _, exponent = text.partition("e")
        decimals = len(mantissa.partition(".")[2])
        unit = 10.0 ** (-decimals + (int(exponent) if exponent else 0))
        out.append((float(text), unit))
    return out


def tables(text):
    """``{name: (line number, rows)}`` of the marked tables of a file; rows as lists of
    cells, the header left out."""
    lines, found = text.splitlines(), {}
    for i, line in enumerate(lines):
        m = MARKER.search(line)
        if not m:
            continue
        j = i + 1
        while j < len(lines) and not lines[j].startswith("|"):
            j += 1
        rows = []
        while j < len(lines) and lines[j].startswith("|"):
            cells = [c.strip() for c in lines[j].strip().strip("|").split("|")]
            if not all(set(c) <= set("-: ") for c in cells):
                rows.append(cells)
            j += 1
        found[m.group(1)] = (i + 1, rows[1:])
    return found


def drifted_cell(cell, value):
    """Whether the measured ``value`` of a cell differs from the printed ``cell``: a text
    that is not the same, or a number that rounds otherwise at its printed digits; None: a
    cell that is no measurement (a value quoted from elsewhere)."""
    if value is None:
        return False
    if isinstance(value, str):
        return value != cell
    printed = printed_numbers(cell)
    value = list(value)
    return len(printed) != len(value) or any(
        not (math.isfinite(m) and abs(m - v) <= 0.5 * u * (1 + 1e-9))
        for (v, u), m in zip(printed, value))


def compare(rows, measured, keys=1):
    """``[(row, printed cells, measured cells, drifted)]`` of ``rows`` against ``measured``;
    a row that was not measured drifts, and so does a measured row the table lacks. An empty
    key cell repeats the one above it (a table's way of grouping rows)."""
    out, seen, above = [], set(), [""] * keys
    for cells in rows:
        cells = [c or a for c, a in zip(cells[:keys], above)] + cells[keys:]
        above = cells[:keys]
        key = cells[0] if keys == 1 else tuple(cells[:keys])
        seen.add(key)
        values = measured.get(key)
        if values is None or len(values) != len(cells) - keys:
            out.append((key, cells[keys:], values, True))
            continue
        out.append((key, cells[keys:], values,
                    any(drifted_cell(c, v) for c, v in zip(cells[keys:], values))))
    out += [(key, None, values, True) for key, values in measured.items() if key not in seen]
    return out


def _shown(values):
    if values is None:
        return "not in the table"
    return " | ".join("(quoted)" if v is None else v if isinstance(v, str)
                      else " ".join(f"{x:.6g}" for x in v) for v in values)


def check(claims, files=None, log=print, root=ROOT):
    """Measure ``claims`` (those of ``files`` if given) and compare them with their tables
    in the files under ``root``; returns the number of problems (drifted rows, missing tables
    or claims)."""
    problems = 0
    names = {c.name for c in CLAIMS}
    paths = ["README.md"] + sorted(f"docs/{d.name}" for d in (root / "docs").glob("*.md"))
    marked = {p: tables((root / p).read_text()) for p in paths
              if (root / p).is_file() and (not files or p in files)}
    for path, found in marked.items():
        for name in found:
            if name not in names:
                log(f"{path}: marked table {name!r} has no claim in check_docs.CLAIMS")
                problems += 1
    for claim in claims:
        if files and claim.file not in files:
            continue
        found = marked.get(claim.file, {}).get(claim.name)
        if found is None:
            log(f"{claim.file}: no table marked <!-- measured: {claim.name} -->")
            problems += 1
            continue
        line, rows = found
        log(f"{claim.file}:{line} {claim.name} (measured by {claim.command})")
        for key, printed, values, drifted in compare(rows, claim.measure(), claim.keys):
            label = key if isinstance(key, str) else " ".join(key)
            log(f"  {'DRIFTED' if drifted else 'ok':7s} {label}: docs "
                f"{'not in the table' if printed is None else ' | '.join(printed)}; "
                f"measured {_shown(values)}")
            problems += drifted
    return problems


# ---- the claims ------------------------------------------------------------------------

@functools.cache
def _run(name, overrides=()):
    """``fwmav.simulate`` of the shipped scenario ``name`` with ``overrides`` (a tuple of
    items), once per check: several tables quote the same run."""
    from fwmav.scenarios.model import load_scenario
    from fwmav.simulation import simulate
    return simulate(load_scenario(name, dict(overrides)))


def metrics(name, overrides=None, window=(None, None)):
    """``{axis: metrics row}`` of the run (:func:`fwmav.analysis.metrics.tracking_metrics`,
    over the command line's window unless given)."""
    from fwmav.analysis.metrics import tracking_metrics
    result = _run(name, tuple(sorted((overrides or {}).items())))
    return {r["axis"]: r for r in tracking_metrics(result, *window)}


def _example(module):
    """A module of examples/envs (imported as its scripts import one another)."""
    import importlib
    path = str(ROOT / "examples" / "envs")
    if path not in sys.path:
        sys.path.insert(0, path)
    return importlib.import_module(module)


def paper_results():
    """README.md, "What it shows": the paper's four scenarios on the hummingbird robot, roll's
    rms and largest error and x's rms error over [5, 20] s, as ``fwmav reproduce`` writes them
    in metrics.csv, and each scenario's rtol."""
    from fwmav.scenarios.model import PAPER_SCENARIOS, load_scenario
    equations = {"paper-pd": "(81)", "paper-model-based": "(18)", "paper-nn-full-state": "(24)",
                 "paper-nn-output-feedback": "(46)"}
    out = {}
    for name in PAPER_SCENARIOS:
        rows = metrics(name)
        out[f"`{name}` {equations[name]}"] = [[rows["roll"]["rms_error"]],
                                              [rows["roll"]["max_error"]],
                                              [rows["x"]["rms_error"]],
                                              [load_scenario(name).rtol]]
    return out


def realistic_errors():
    """docs/realistic-results.md: each realistic run's attitude rms per axis and max (rad)
    and position rms per axis (mm) over [5, 20] s, as ``fwmav reproduce --set realistic``
    writes them in metrics.csv."""
    from fwmav.scenarios.model import REALISTIC_SCENARIOS
    out = {}
    for name in REALISTIC_SCENARIOS:
        rows = metrics(name)
        out[name] = [[rows[a]["rms_error"] for a in ("roll", "pitch", "yaw")],
                     [max(rows[a]["max_error"] for a in ("roll", "pitch", "yaw"))],
                     [1e3 * rows[a]["rms_error"] for a in ("x", "y", "z")]]
    return out


def rms_and_max(name, overrides=None, axes=("x", "y", "z", "roll", "yaw")):
    """``[[rms, max], ...]`` of a run's errors per axis over the command line's window."""
    rows = metrics(name, overrides)
    return [[rows[a]["rms_error"], rows[a]["max_error"]] for a in axes]


AVERAGED = {"plant.model": "flapping-averaged"}


def flapping_hover_errors():
    """docs/flapping-results.md, "Hover": ``flapping-hover`` on the beating wings and on the
    averaged plant, rms and largest errors over [5, 10] s."""
    return {"flapping-averaged": rms_and_max("flapping-hover", AVERAGED),
            "flapping": rms_and_max("flapping-hover")}


def flapping_laws_errors():
    """docs/flapping-results.md: the three attitude laws on the wings and averaged, over
    [5, 20] s."""
    out = {}
    for label, name in (("model-based", "flapping-model-based"),
                        ("NN full state", "flapping-nn-full-state"),
                        ("NN output feedback", "flapping-nn-output-feedback")):
        out[label, "flapping-averaged"] = rms_and_max(name, AVERAGED)
        out[label, "flapping"] = rms_and_max(name)
    return out


def motor_hover_errors():
    """docs/flapping-results.md, "Motor-driven hover": ``flapping-motor-hover`` beside
    ``flapping-hover``, over [5, 10] s."""
    return {"flapping-motor": rms_and_max("flapping-motor-hover"),
            "flapping (flapping-hover)": rms_and_max("flapping-hover")}


@functools.cache
def printed_table(*argv):
    """The last markdown table a script of the project prints (``python ARGV``, run in a
    scratch directory): ``{first cell: [cells]}``, a cell with numbers as their values, one
    without as its text."""
    with tempfile.TemporaryDirectory() as tmp:
        out = subprocess.run([sys.executable, *(str(ROOT / a) if a.endswith(".py") else a
                                                for a in argv)],
                             cwd=tmp, capture_output=True, text=True, check=True).stdout
    blocks, block = [], []
    for line in out.splitlines() + [""]:
        if line.startswith("|"):
            block.append(line)
        elif block:
            blocks, block = blocks + [block], []
    _, rows = tables("<!-- measured: last -->\n" + "\n".join(blocks[-1]))["last"]
    return {cells[0]: [[v for v, _ in printed_numbers(c)] or c for c in cells[1:]]
            for cells in rows}


def compare_controllers():
    """docs/new-controller.md: the paper's four laws and the LQR on the hummingbird robot
    (examples/custom_controller/compare.py)."""
    return printed_table("examples/custom_controller/compare.py", "--no-figures")


def linearised_loops():
    """docs/new-controller.md: each loop linearised at hover, its prediction of the error and
    the runs (examples/custom_controller/linearised.py; the last column, the runs with the
    reference, is compare.py's largest attitude error)."""
    loops = printed_table("examples/custom_controller/linearised.py")
    runs = compare_controllers()
    return {name: cells[:-1] + [runs[name][2]] for name, cells in loops.items()}


def faster_controller_errors():
    """docs/flapping-results.md, "A controller faster than the wingbeat": rms errors over
    [5, 20] s at N = 1 and 4 samples a wingbeat (and two ε of the output-feedback law)."""
    from fwmav.status import Outcome
    f = 34.0
    rows = [("flapping-model-based", n, plant, {}) for n in "14" for plant in ("wings",
                                                                              "averaged")]
    rows += [("flapping-nn-full-state", "1", "wings", {}),
             ("flapping-nn-full-state", "4", "wings", {}),
             ("flapping-nn-full-state", "4", "averaged", {}),
             ("flapping-nn-output-feedback", "1", "wings", {}),
             ("flapping-nn-output-feedback", "4", "wings", {}),
             ("flapping-nn-output-feedback", "4, ε = 0.01 s", "wings",
              {"attitude.high_gain_observer.epsilon": 0.01}),
             ("flapping-nn-output-feedback", "4, ε = 0.006 s", "wings",
              {"attitude.high_gain_observer.epsilon": 0.006}),
             ("flapping-nn-output-feedback", "4, ε = 0.006 s", "averaged",
              {"attitude.high_gain_observer.epsilon": 0.006})]
    out = {}
    for name, n, plant, extra in rows:
        overrides = {**extra, **({"control.sample_rate": 4 * f} if n.startswith("4") else {}),
                     **(AVERAGED if plant == "averaged" else {})}
        result = _run(name, tuple(sorted(overrides.items())))
        key = (f"`{name}`", n, plant)
        if not result.succeeded:                  # the row says how and when
            outcome = Outcome(result.status)
            verb = ("lost" if outcome in (Outcome.POSITION_ERROR_LIMIT,
                                          Outcome.ATTITUDE_ERROR_LIMIT) else "diverges")
            out[key] = [f"{verb} at {result.t_stop:.2g} s ({outcome.label.replace('_', ' ')})"
                        ] + [""] * 5
            continue
        rows = metrics(name, overrides)
        out[key] = [[rows[a]["rms_error"]] for a in ("x", "y", "z", "roll", "pitch", "yaw")]
    return out


def motor_sensitivities():
    """docs/flapping-results.md: the allocation in volts of flapping-hummingbird (18 V limit)
    per Flappy's commands, beside Flappy's own (``motor_allocation.FLAPPY``)."""
    from fwmav.vehicle.flapping.motor_allocation import FLAPPY, FLAPPY_SCALE, identify_motor
    from fwmav.vehicle.model import load_vehicle
    alloc = identify_motor(load_vehicle("flapping-hummingbird"), 18.0)
    ours = [b * k for b, k in zip(alloc.sensitivity.diagonal(), FLAPPY_SCALE)]
    rows = ("thrust / voltage amplitude", "roll / Flappy's differential δ (+δ left, −δ right)",
            "pitch / bias", "yaw / split cycle")
    return {"hover": [[alloc.hover_voltage], None],            # Flappy's, from its paper
            **{row: [[value], [flappy]] for row, value, flappy in zip(rows, ours, FLAPPY)}}


def motor_trajectory_errors():
    """docs/flapping-results.md: ``flapping-motor-model-based`` beside ``flapping-model-based``,
    rms errors over [10, 20] s."""
    out = {}
    for row, name in (("motor-driven wings", "flapping-motor-model-based"),
                      ("prescribed wings (`flapping-model-based`)", "flapping-model-based")):
        rows = metrics(name, window=(10.0, 20.0))
        out[row] = [[rows[a]["rms_error"]] for a in ("x", "y", "z", "roll", "pitch", "yaw")]
    return out


def baseline_returns():
    """docs/envs.md: the returns, steps and outcomes over seeds 0-4 of the model-based policy
    and of the hover action on every environment (examples/envs/baseline_returns.py)."""
    return {(f"`{env_id}`", plant, policy): [[mean, std], [steps], ended]
            for (env_id, plant, policy), (mean, std, steps, ended)
            in _example("baseline_returns").measure().items()}


def policy_evaluation(plant):
    """docs/envs.md: the shipped Hover policy of ``plant`` and the baseline over seeds 100-119
    and randomised over 1000-1099 (``train_sb3.py --evaluate``, which needs no PyTorch)."""
    def measure():
        from fwmav.envs import load_policy
        policy = ROOT / "examples" / "envs" / "policies" / f"hover-{plant}.npz"
        result = _example("train_sb3").evaluation(plant, load_policy(policy))
        name = {"rigid": "PPO, `hover-rigid.npz`",
                "flapping": "PPO after imitation, `hover-flapping.npz`"}[plant]
        out = {}
        for key, who, episodes in (("policy", name, "seeds 100–119"),
                                   ("baseline", "model-based baseline", "seeds 100–119"),
                                   ("policy_randomised", name, "randomised, 1000–1099"),
                                   ("baseline_randomised", "model-based baseline",
                                    "randomised, 1000–1099")):
            r = result[key]
            out[who, episodes] = [[r["return_mean"], r["return_std"]],
                                  [r["full_length"], r["episodes"]],
                                  [1e3 * r["position_rms_m"]], [1e3 * r["attitude_rms_rad"]]]
        return out
    return measure


CLAIMS = [
    Claim("paper-results", "README.md", "fwmav reproduce", paper_results, cheap=True),
    Claim("realistic-errors", "docs/realistic-results.md", "fwmav reproduce --set realistic",
          realistic_errors, cheap=True),
    Claim("flapping-hover-errors", "docs/flapping-results.md", "fwmav simulate flapping-hover "
          "(and --param 'plant.model=\"flapping-averaged\"')", flapping_hover_errors,
          cheap=True),
    Claim("flapping-laws-errors", "docs/flapping-results.md", "fwmav simulate "
          "flapping-model-based, flapping-nn-full-state, flapping-nn-output-feedback (and "
          "averaged)", flapping_laws_errors, keys=2),
    Claim("motor-hover-errors", "docs/flapping-results.md", "fwmav simulate "
          "flapping-motor-hover", motor_hover_errors, cheap=True),
    Claim("new-controller-results", "docs/new-controller.md",
          "python examples/custom_controller/compare.py", compare_controllers, cheap=True),
    Claim("linearised-loops", "docs/new-controller.md",
          "python examples/custom_controller/linearised.py (and compare.py)", linearised_loops,
          cheap=True),
    Claim("faster-controller-errors", "docs/flapping-results.md", "fwmav simulate SCENARIO "
          "--param control.sample_rate=136 (and the plant averaged, "
          "attitude.high_gain_observer.epsilon)",
          faster_controller_errors, keys=3),
    Claim("motor-sensitivities", "docs/flapping-results.md", "fwmav.vehicle.flapping."
          "motor_allocation.identify_motor (fwmav simulate flapping-motor-hover prints it)",
          motor_sensitivities, cheap=True),
    Claim("motor-trajectory-errors", "docs/flapping-results.md", "fwmav simulate "
          "flapping-motor-model-based and flapping-model-based", motor_trajectory_errors),
    Claim("baseline-returns", "docs/envs.md", "python examples/envs/baseline_returns.py",
          baseline_returns, keys=3),
    Claim("hover-rigid-evaluation", "docs/envs.md",
          "python examples/envs/train_sb3.py --evaluate examples/envs/policies/hover-rigid.npz",
          policy_evaluation("rigid"), keys=2),
    Claim("hover-flapping-evaluation", "docs/envs.md",
          "python examples/envs/train_sb3.py --plant flapping --evaluate "
          "examples/envs/policies/hover-flapping.npz", policy_evaluation("flapping"), keys=2),
]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("files", nargs="*", help="check only these files (paths from the root)")
    ap.add_argument("--cheap", action="store_true", help="only the claims the tests run")
    args = ap.parse_args(argv)
    files = [str(Path(f).resolve().relative_to(ROOT)) if Path(f).exists() else f
             for f in args.files]
    unknown = [f for f in files if not (ROOT / f).is_file()]
    if unknown:
        ap.error(f"no such file: {', '.join(unknown)}")
    claims = [c for c in CLAIMS if c.cheap or not args.cheap]
    problems = check(claims, files or None)
    print("all claims hold" if not problems else f"{problems} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
