"""Ctrl-C: a real ``fwmav`` process exits 130 with one line, and leaves no partial output."""
import os
import signal
import subprocess
import sys
import time

import pytest

from fwmav.interrupt import GRACE, RETRY, compiled_code, handled, uninterrupted

pytestmark = pytest.mark.skipif(os.name != "posix", reason="sends SIGINT to a process group")


def _cpu_seconds(pid):
    """CPU time (user + system) that process ``pid`` has used so far."""
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _interrupt(args, after, work, env=None, cpu=True):
    """Start ``fwmav ARGS`` in ``work`` in its own process group, send SIGINT to the group
    (as a terminal's Ctrl-C does) once it has used ``after`` seconds of CPU (``cpu``; of
    wall time otherwise, or where /proc is missing); return (exit code, stderr, seconds it
    took to stop)."""
    work.mkdir()
    proc = subprocess.Popen([sys.executable, "-m", "fwmav.cli", *args], cwd=work,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True, env={**os.environ, **(env or {})})
    start = time.perf_counter()
    while cpu and os.path.exists(f"/proc/{proc.pid}/stat") and time.perf_counter() - start < 30:
        if _cpu_seconds(proc.pid) >= after:
            break
        time.sleep(0.05)
    else:
        time.sleep(max(0.0, after - (time.perf_counter() - start)))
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
    # A warm start takes 1.3 s of CPU to reach the integrator; 200 s at rtol 1e-10 then take
    # tens of seconds, and the signal arrives inside the compiled integrator, which used to turn it into "SystemError: ... returned a result with an
    # exception set" and exit 1.
    code, err, took = _interrupt(["simulate", "paper-nn-output-feedback", "--rtol", "1e-10",
                                  "--duration", "200"], 3.0, tmp_path / "work")
    _assert_interrupted(code, err, tmp_path / "work")
    assert took < 10


def test_ctrl_c_while_the_tethered_motor_settles_exits_130_within_a_second(tmp_path):
    # 5000 wingbeats take about 30 s; they used to be one compiled call, which the
    # interrupt waited for.
    code, err, took = _interrupt(["tethered", "flapping-hummingbird", "--drive", "motor",
                                  "--voltage", "10", "--settle", "5000", "--out", "o"], 3.0,
                                 tmp_path / "work")
    _assert_interrupted(code, err, tmp_path / "work")
    assert took < 1.5


def test_ctrl_c_in_reproduce_stops_the_workers_and_exits_130(tmp_path):
    # The workers compute; the main process waits (its CPU time says nothing).
    code, err, took = _interrupt(["reproduce"], 3.0, tmp_path / "work", cpu=False)
    _assert_interrupted(code, err, tmp_path / "work")
    assert took < 10


def test_ctrl_c_while_numba_compiles_exits_130_at_once(tmp_path):
    code, err, took = _interrupt(["simulate", "paper-model-based"], 4.0, tmp_path / "work",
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


_CALLBACK = """
def {name}():
    signal.raise_signal(signal.SIGINT)
    return "returned"
"""


@pytest.mark.parametrize("name, filename", [
    # numba's compiled code calls this; an exception in it becomes SystemError
    ("_numba_unpickle", __file__),
    # llvmlite runs while numba compiles; LLVM calls back into it from ctypes
    ("_raw_object_cache_notify", os.path.join(os.sep, "site", "llvmlite", "binding", "x.py")),
    # a WeakKeyDictionary's callback, run from C at any allocation
    ("remove", os.path.join(os.sep, "lib", "python3", "weakref.py")),
])
def test_an_interrupt_inside_a_callback_from_c_is_raised_just_after_it(name, filename):
    space = {"signal": signal}
    exec(compile(_CALLBACK.format(name=name), filename, "exec"), space)
    with pytest.raises(KeyboardInterrupt):
        with handled():
            assert space[name]() == "returned"
            end = time.perf_counter() + 50 * RETRY
            while time.perf_counter() < end:        # asked again within RETRY
                pass
            pytest.fail("the interrupt was lost")
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_an_interrupt_inside_a_finaliser_is_not_lost():
    class Held:
        def __del__(self):
            signal.raise_signal(signal.SIGINT)
    with pytest.raises(KeyboardInterrupt):
        with handled():
            Held()                                   # finalised at once
            end = time.perf_counter() + 50 * RETRY
            while time.perf_counter() < end:
                pass
            pytest.fail("the interrupt was lost")


@pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning")
def test_an_interrupt_dropped_by_python_in_a_weakref_callback_comes_again():
    import weakref

    class Thing:
        pass
    thing = Thing()
    ref = weakref.ref(thing, lambda _: signal.raise_signal(signal.SIGINT))
    with pytest.raises(KeyboardInterrupt):
        with handled():
            del thing           # the callback's KeyboardInterrupt is "ignored" by Python
            end = time.perf_counter() + 3 * GRACE
            while time.perf_counter() < end:
                pass
            pytest.fail("the interrupt was lost")
    assert ref() is None


def test_an_interrupt_inside_code_run_by_eval_is_raised_after_it():
    # Leaving eval() of a string, a KeyboardInterrupt makes CPython 3.11 end the process by
    # SIGINT (status -2) at exit, whatever the command returned.
    with pytest.raises(KeyboardInterrupt):
        with handled():
            assert eval("__import__('signal').raise_signal(2) or 'returned'") == "returned"
            end = time.perf_counter() + 50 * RETRY
            while time.perf_counter() < end:
                pass
            pytest.fail("the interrupt was lost")


def test_a_slow_cleanup_after_an_interrupt_is_not_interrupted_again():
    cleaned = False
    with pytest.raises(KeyboardInterrupt):
        with handled():
            try:
                signal.raise_signal(signal.SIGINT)
            finally:
                end = time.perf_counter() + 3 * GRACE     # e.g. waiting for workers
                while time.perf_counter() < end:
                    pass
                cleaned = True
    assert cleaned


def test_once_a_whole_command_has_ended_a_late_ctrl_c_cannot_kill_its_shutdown():
    previous = signal.getsignal(signal.SIGINT)
    try:
        with handled(final=True):
            pass
        assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN
        with handled():
            pass
    finally:
        signal.signal(signal.SIGINT, previous)


STUCK = '''
import sys
from numba import njit
from fwmav.interrupt import handled

@njit
def stuck(n):
    s = 0.0
    k = 0
    while s >= 0.0 and n > 0:   # never ends for n > 0: a user's law caught in a loop
        k += 1
        s = s * 0.5 + (k % 2) * 0.0
    return s

stuck(0)                    # compiled before the signal (compilation may be interrupted)
with handled(final=True):
    print("looping", flush=True)
    stuck(2)
'''


def test_a_second_ctrl_c_ends_a_compiled_loop_that_never_returns(tmp_path):
    script = tmp_path / "stuck.py"
    script.write_text(STUCK)
    proc = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        assert proc.stdout.readline().strip() == "looping"
        time.sleep(0.3)
        os.killpg(proc.pid, signal.SIGINT)      # the first cannot reach Python ...
        time.sleep(1.0)
        assert proc.poll() is None
        os.killpg(proc.pid, signal.SIGINT)      # ... the second ends it by the signal
        proc.communicate(timeout=10)
        assert proc.returncode == -signal.SIGINT    # a shell reports 130
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
