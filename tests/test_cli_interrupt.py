"""Ctrl-C: a real ``fwmav`` process exits 130 with one line, and leaves no partial output."""
import os
import signal
import subprocess
import sys
import time

import pytest

from fwmav.interrupt import compiled_code, uninterrupted

pytestmark = pytest.mark.skipif(os.name != "posix", reason="sends SIGINT to a process group")


def _interrupt(args, after, work, env=None):
    """Start ``fwmav ARGS`` in ``work`` in its own process group, send SIGINT to the group
    (as a terminal's Ctrl-C does) after ``after`` seconds; return (exit code, stderr,
    seconds it took to stop)."""
    work.mkdir()
    proc = subprocess.Popen([sys.executable, "-m", "fwmav.cli", *args], cwd=work,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True, env={**os.environ, **(env or {})})
    time.sleep(after)
    sent = time.perf_counter()
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    took = time.perf_counter() - sent
    time.sleep(0.3)
    with pytest.raises(ProcessLookupError):     # no worker outlives the command
        os.killpg(proc.pid, 0)
    return proc.returncode, err, took


def _assert_interrupted(code, err, work):
    assert code == 130, err
    assert err.strip().splitlines()[-1] == "fwmav: interrupted"
    assert "Traceback" not in err and "Error" not in err
    assert list(work.iterdir()) == []           # no output, complete or partial


def test_ctrl_c_in_the_compiled_integrator_exits_130(tmp_path):
    # 200 s at rtol 1e-10 takes tens of seconds: the signal arrives inside the compiled
    # integrator, which used to turn it into "SystemError: ... returned a result with an
    # exception set" and exit 1.
    code, err, took = _interrupt(["simulate", "paper-nn-output-feedback", "--rtol", "1e-10",
                                  "--duration", "200"], 4.0, tmp_path / "work")
    _assert_interrupted(code, err, tmp_path / "work")
    assert took < 10


def test_ctrl_c_in_reproduce_stops_the_workers_and_exits_130(tmp_path):
    code, err, took = _interrupt(["reproduce"], 3.0, tmp_path / "work")
    _assert_interrupted(code, err, tmp_path / "work")
    assert took < 10


def test_ctrl_c_while_numba_compiles_exits_130_at_once(tmp_path):
    code, err, took = _interrupt(["simulate", "paper-model-based"], 3.0, tmp_path / "work",
                                 env={"NUMBA_CACHE_DIR": str(tmp_path / "cache")})
    _assert_interrupted(code, err, tmp_path / "work")
    assert took < 5                              # not after the compilation


def test_sigint_inside_compiled_code_is_raised_when_the_block_ends():
    reached = False
    with pytest.raises(KeyboardInterrupt):
        with compiled_code():
            signal.raise_signal(signal.SIGINT)
            reached = True
    assert reached
    with pytest.raises(KeyboardInterrupt):
        with uninterrupted():
            signal.raise_signal(signal.SIGINT)
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
