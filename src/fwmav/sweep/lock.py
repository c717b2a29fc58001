"""One sweep per output directory at a time: an advisory lock on ``DIR/.lock``.

The lock is ``flock`` (``msvcrt.locking`` on Windows) on an open file, so the operating
system releases it when the process ends, however it ends (``kill -9`` included): a
stale lock never blocks a resume. The file records the holder's pid for the message.
"""
import os
from pathlib import Path

from ..errors import ConfigError

try:
    import fcntl
except ImportError:     # Windows
    fcntl = None
    import msvcrt


def _try_lock(fd):
    try:
        if fcntl is not None:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        else:
            msvcrt.locking(fd, msvcrt.LK_NBLCK, 1)
        return True
    except OSError:
        return False


class DirectoryLock:
    """Exclusive use of ``directory`` by this process; re-entrant within one object.

    ``with lock:`` raises :class:`ConfigError` ("DIR is in use by another sweep (pid N)")
    if another process holds it.
    """

    def __init__(self, directory):
        self.dir = Path(directory)
        self.path = self.dir / ".lock"
        self._fd = None
        self._depth = 0

    def acquire(self):
        if self._depth:
            self._depth += 1
            return
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o666)
        if not _try_lock(fd):
            try:
                pid = os.read(fd, 32).decode(errors="replace").strip() or "unknown"
            except OSError:
                pid = "unknown"
            finally:
                os.close(fd)
            raise ConfigError(f"{self.dir} is in use by another sweep (pid {pid}); wait for "
                              f"it to finish or choose another --out")
        os.ftruncate(fd, 0)
        os.write(fd, str(os.getpid()).encode())
        self._fd, self._depth = fd, 1

    def release(self):
        if not self._depth:
            return
        self._depth -= 1
        if self._depth == 0:
            fd, self._fd = self._fd, None
            try:
                os.ftruncate(fd, 0)     # the pid of a holder that has gone would mislead
            finally:
                os.close(fd)            # closing releases the lock

    @property
    def held(self):
        return self._depth > 0

    def __enter__(self):
        self.acquire()
        return self

    def __exit__(self, *exc):
        self.release()
