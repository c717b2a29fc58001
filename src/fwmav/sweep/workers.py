"""Local worker processes of a sweep: they end with it, and a dead one costs only its runs.

- **Workers end with their sweep.** Each worker asks the kernel for ``SIGKILL`` when
  the sweep process dies (``prctl(PR_SET_PDEATHSIG)``, Linux) and, everywhere on POSIX,
  runs a thread that ends it when its parent process changes (the sweep was killed and
  the worker re-parented). Workers ignore ``SIGINT``: Ctrl-C is the sweep's to handle,
  and it stops them at once.
- **A dead worker is not a dead sweep.** A pool whose worker dies (a segmentation fault,
  the out-of-memory killer, ``kill -9``) breaks, and every task in flight on it fails.
  :func:`run_pool` keeps few tasks in flight and hands those back; the sweep then runs
  each of their runs alone in a process of its own (:func:`run_alone`), so a run that
  kills its process again is a ``worker_lost`` row with the signal or exit code, and
  the others get their rows. The remaining tasks go to a fresh pool.
"""
import ctypes
import multiprocessing
import os
import signal
import sys
import threading
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool

PR_SET_PDEATHSIG = 1
#: Seconds between two looks of a worker at its parent (where ``prctl`` is missing).
WATCH_INTERVAL = 0.5


def watch_parent(parent, interval=WATCH_INTERVAL):
    """In a child: end this process as soon as its parent ``parent`` is no longer it."""
    def watch():
        while os.getppid() == parent:
            time.sleep(interval)
        os._exit(1)
    threading.Thread(target=watch, name="fwmav-watch-parent", daemon=True).start()


def worker_init(parent):
    """Initializer of a sweep's worker process (``parent``: the sweep's pid)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if sys.platform.startswith("linux"):
        try:
            ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, int(signal.SIGKILL),
                                                    0, 0, 0)
        except (OSError, AttributeError):
            pass
    if os.name == "posix":
        if os.getppid() != parent:      # the sweep died before the request above
            os._exit(1)
        watch_parent(parent)


def new_pool(jobs):
    return ProcessPoolExecutor(max_workers=jobs, initializer=worker_init,
                               initargs=(os.getpid(),))


def stop(pool, now=False):
    """Shut ``pool`` down; ``now`` ends its workers without waiting for their tasks."""
    if now:
        for proc in list((getattr(pool, "_processes", None) or {}).values()):
            proc.kill()
    pool.shutdown(wait=True, cancel_futures=True)


def run_pool(queue, jobs, task, collect, warm_up=None):
    """Run the chunks of ``queue`` (a deque, emptied as they are sent) on a fresh pool.

    ``collect`` receives the result of every task that finishes. At most ``2 * jobs``
    tasks are in flight. Returns ``[]`` when ``queue`` is done, or the chunks lost with
    the pool when one of its workers died (the rest stay in ``queue``). ``warm_up(pool)``
    is called first (e.g. to compile on the workers).
    """
    pool = new_pool(jobs)
    inflight, lost = {}, []
    try:
        if warm_up is not None:
            try:
                warm_up(pool)
            except BrokenProcessPool:
                return []
        while (queue or inflight) and not lost:
            while queue and len(inflight) < 2 * jobs:
                chunk = queue.popleft()
                inflight[pool.submit(task, chunk)] = chunk
            done, _ = wait(inflight, return_when=FIRST_COMPLETED)
            if any(isinstance(f.exception(), BrokenProcessPool) for f in done):
                done = wait(inflight).done      # the others fail with the pool, or finished
            for future in done:
                chunk = inflight.pop(future)
                if isinstance(future.exception(), BrokenProcessPool):
                    lost.append(chunk)
                else:
                    collect(future.result())
    except BaseException:
        stop(pool, now=True)
        raise
    stop(pool)
    return lost


def _death(exitcode):
    if exitcode is not None and exitcode < 0:
        try:
            return f"killed by signal {signal.Signals(-exitcode).name}"
        except ValueError:
            return f"killed by signal {-exitcode}"
    return f"exited with code {exitcode}"


def _alone(task, item, conn, parent):
    worker_init(parent)
    conn.send(task(item))
    conn.close()


def run_alone(task, item):
    """``task(item)`` in a process of its own: ``(result, None)`` or ``(None, why it died)``."""
    ctx = multiprocessing.get_context()
    receive, send = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_alone, args=(task, item, send, os.getpid()), daemon=True)
    proc.start()
    send.close()
    try:
        try:
            result = receive.recv()
        except EOFError:
            result = None
        proc.join()
    except BaseException:
        proc.kill()
        proc.join()
        raise
    finally:
        receive.close()
    return (result, None) if result is not None else (None, _death(proc.exitcode))
