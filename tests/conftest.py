"""Suite-wide setup."""
import signal

# A shell that starts a command in the background without job control (``cmd &`` in a
# script) starts it with SIGINT ignored, and every process it starts inherits that. The
# tests of Ctrl-C (test_cli_interrupt.py, sweep/test_faults.py) deliver SIGINT, in this
# process and in commands they start: give it back its default meaning first.
if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)


import pytest  # noqa: E402

#: Two wingbeats of flapping-hover recorded 50 times a wingbeat (the animation's test run).
FLAPPING_FINE = ["simulate", "flapping-hover", "--duration", repr(2 / 34),
                 "--param", f"scenario.output_step={1 / (50 * 34)!r}", "--no-figures"]


@pytest.fixture(scope="session")
def flapping_run(tmp_path_factory):
    """A run directory of :data:`FLAPPING_FINE`, written by ``fwmav simulate``."""
    from fwmav.cli import main
    out = tmp_path_factory.mktemp("runs") / "flapping"
    assert main([*FLAPPING_FINE, "--out", str(out)]) == 0
    return out


@pytest.fixture(scope="session")
def rigid_runs(tmp_path_factory):
    """Two run directories of ``fwmav simulate`` on the unit vehicle: paper-pd and
    paper-model-based, 0.3 s, figures included."""
    from fwmav.cli import main
    base = tmp_path_factory.mktemp("runs")
    outs = []
    for scenario in ("paper-pd", "paper-model-based"):
        out = base / scenario
        assert main(["simulate", scenario, "--vehicle", "unit", "--duration", "0.3",
                     "--out", str(out)]) == 0
        outs.append(out)
    return outs
