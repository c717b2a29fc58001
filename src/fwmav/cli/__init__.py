"""The ``fwmav`` command line: ``simulate``, ``reproduce``, ``check``, ``sweep``, ``tethered``,
``list``, ``show`` and ``fields``; ``plot``, ``animate`` and ``report`` for runs already made.

Exit codes: 0 success; 1 a run failed or diverged (``simulate``, ``reproduce``,
``tethered``), a stability condition is violated (``check``), or an output could not be
written; 2 bad
input (unknown scenario or vehicle, malformed TOML, a non-positive-definite inertia,
a bad option value, an output directory that fwmav did not write, ...), reported as
one line ``fwmav: error: ...`` before anything is computed or created; 130
interrupted (Ctrl-C), reported as ``fwmav: interrupted``, every output file then
complete or absent.

Each command writes into its own directory, by default ``out/simulate/SCENARIO-VEHICLE``
and ``out/reproduce/SET-VEHICLE`` (:mod:`fwmav.output`: written aside and swapped into
place whole, with a manifest ``run.json``).
"""
import argparse
import gc
import math
import os
import sys

from ..errors import ComponentError, ConfigError
from .commands import (EXIT_INPUT_ERROR, EXIT_INTERRUPTED, EXIT_RUN_FAILED, cmd_check,
                       cmd_list, cmd_reproduce, cmd_show, cmd_simulate, cmd_sweep)
from .fields import add_parser as add_fields
from .tethered import add_parser as add_tethered
from .views import add_parsers as add_views

SWEEP_EPILOG = """\
a sweep specification, for example:

  [sweep]
  scenarios = ["realistic-model-based", "realistic-nn-full-state"]
  mode = "random"          # or "grid": the product of every parameter's values
  samples = 200            # runs per scenario (random mode)
  seed = 0

  [parameters."model_error.inertia_scale"]   # any scenario field by its dotted name,
  uniform = [0.8, 1.2]                       # or a vehicle field as "vehicle.mass"
  size = 3                                   # one draw per axis
  [parameters."sensors.seed"]
  integers = [0, 1000000]

every key, its type and default: docs/file-formats.md, "Sweep specifications"
"""


def _positive_float(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be positive: {text!r}")
    return value


def _positive_finite(text):
    value = _positive_float(text)
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be finite: {text!r}")
    return value


def directory_name(text):
    """An output directory's name: not empty."""
    if not text.strip():
        raise argparse.ArgumentTypeError("give a directory to write into (got an empty name)")
    return text


def whole_number(minimum, maximum=None):
    """An argparse type: a whole number of at least ``minimum`` (and at most ``maximum``)."""
    def parse(text):
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be at least {minimum}: {text!r}")
        if maximum is not None and value > maximum:
            raise argparse.ArgumentTypeError(f"must be at most {maximum}: {text!r}")
        return value
    return parse


_positive_int = whole_number(1)


class _Parser(argparse.ArgumentParser):
    """Usage errors as one line ``fwmav: error: ...`` and exit 2, like every bad input."""

    def error(self, message):
        self.exit(EXIT_INPUT_ERROR, f"fwmav: error: {message} (see '{self.prog} --help')\n")


class _Version(argparse.Action):
    """``--version``: the installed package's version, looked up only when asked."""

    def __init__(self, option_strings, dest, **kwargs):
        super().__init__(option_strings, dest, nargs=0, default=argparse.SUPPRESS, **kwargs)

    def __call__(self, parser, namespace, values, option_string=None):
        from .. import __version__
        print(f"fwmav {__version__}")
        parser.exit()


def build_parser():
    parser = _Parser(
        prog="fwmav", description="Simulate and control flapping-wing micro aerial vehicles "
                                  "(He et al., IEEE Trans. Cybernetics 47(10), 2017).")
    parser.add_argument("--version", action=_Version, help="print the version and exit")
    sub = parser.add_subparsers(dest="command", required=True)
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--vehicle", default=None,
                        help="shipped vehicle name or path to a vehicle TOML file "
                             "(default: the scenario's, hummingbird-robot unless it names "
                             "another)")
    common.add_argument("--rtol", type=_positive_finite, default=None,
                        help="relative tolerance of the integrator, in [1e-13, 1) "
                             "(default: the scenario's)")
    common.add_argument("--duration", type=_positive_finite, default=None,
                        help="override the scenario horizon, s (at least one output step)")
    params = argparse.ArgumentParser(add_help=False)
    params.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                        help="set a scenario field by its dotted name, e.g. "
                             "--param model_error.mass_scale=1.1 (repeatable; VALUE is TOML)")
    p = sub.add_parser("simulate", parents=[common, params], help="run one scenario")
    p.add_argument("scenario", help="shipped scenario name or path to a scenario TOML file")
    p.add_argument("--out", default=None, type=directory_name,
                   help="output directory, replaced whole (default: "
                        "out/simulate/SCENARIO-VEHICLE)")
    p.add_argument("--no-figures", action="store_true",
                   help="write the time series and metrics only, no figures")
    p.set_defaults(func=cmd_simulate)
    p = sub.add_parser("reproduce", parents=[common, params],
                       help="run the paper's four scenarios; write Figures 4-27 and metrics")
    p.add_argument("--set", choices=("paper", "realistic"), default="paper",
                   help="the paper's scenarios (default) or the realistic-* ones, drawn as "
                        "the paper's figures of the same kind")
    p.add_argument("--out", default=None, type=directory_name,
                   help="output directory, replaced whole (default: out/reproduce/SET-VEHICLE)")
    p.add_argument("--jobs", type=_positive_int, default=min(2, os.cpu_count() or 1),
                   help="scenarios simulated in parallel (default: 2)")
    p.set_defaults(func=cmd_reproduce)
    p = sub.add_parser("check", parents=[params], help="evaluate the paper's stability conditions (23), (37), "
                                     "(60), (77) for a scenario on a vehicle")
    p.add_argument("scenario", help="shipped scenario name or path to a scenario TOML file")
    p.add_argument("--vehicle", default=None,
                   help="shipped vehicle name or path to a vehicle TOML file "
                        "(default: the scenario's)")
    p.set_defaults(func=cmd_check)
    p = sub.add_parser("sweep", help="run a grid or random sample of scenario fields; "
                                     "resumable, local or on a Dask cluster",
                       formatter_class=argparse.RawDescriptionHelpFormatter,
                       epilog=SWEEP_EPILOG)
    p.add_argument("spec", help="sweep specification TOML file")
    p.add_argument("--out", default="sweep-out", type=directory_name,
                   help="output directory (default: sweep-out)")
    p.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1),
                   help="local worker processes, at least 1 (default: 2)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="address of a Dask distributed scheduler to run on instead, "
                        "e.g. tcp://host:8786")
    p.add_argument("--batch", type=int, default=2,
                   help="runs per task, at least 1 (default: 2)")
    p.set_defaults(func=cmd_sweep)
    add_tethered(sub, whole_number)
    p = sub.add_parser("list", help="list shipped scenarios, vehicles and components")
    p.set_defaults(func=cmd_list)
    p = sub.add_parser("show", help="print a shipped scenario or vehicle file "
                                    "(fwmav show paper-pd > my-scenario.toml)")
    p.add_argument("name", help="a name that fwmav list shows")
    p.set_defaults(func=cmd_show)
    add_fields(sub)
    add_views(sub, directory_name, _positive_finite)
    return parser




def main(argv=None):
    """Run the command line ``argv`` (default: the process's own); return the exit code.

    Run as the process's command (``argv=None``), a Ctrl-C after the command has ended is
    ignored while the process reports and exits (:func:`fwmav.interrupt.handled`), and the
    objects alive at the end are frozen (:func:`gc.freeze`): the interpreter's final garbage
    collections would otherwise walk the several hundred thousand objects of numba's typing
    and compiled-code registries, 0.15-0.2 s of every command (``benchmarks/bench_startup.py``).
    Nothing is lost by it: every file a command writes is closed (and renamed into place)
    before it returns, and reference-counted objects are still freed.
    """
    from ..interrupt import handled
    try:
        with handled(final=argv is None):
            args = build_parser().parse_args(argv)
            try:
                return args.func(args)
            except SystemExit as exc:     # not argparse's: code the command ran called exit
                print(f"fwmav: error: the run was ended by SystemExit({exc.code!r}), raised by "
                      f"code it ran (a component calling sys.exit?); nothing of it was "
                      f"written", file=sys.stderr)
                return EXIT_RUN_FAILED
    except ConfigError as exc:
        print(f"fwmav: error: {exc}", file=sys.stderr)
        return EXIT_INPUT_ERROR
    except ComponentError as exc:       # a user's law failed before its run began
        print(f"fwmav: error: {exc}", file=sys.stderr)
        return EXIT_RUN_FAILED
    except BrokenPipeError:             # the reader of stdout went away (fwmav fields … | head)
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except OSError as exc:
        print(f"fwmav: error: {exc}", file=sys.stderr)
        return EXIT_RUN_FAILED
    except KeyboardInterrupt:
        print("fwmav: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    finally:
        if argv is None:
            gc.freeze()


if __name__ == "__main__":
    sys.exit(main())
