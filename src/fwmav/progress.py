"""Progress bars and warnings on stderr for the command line.

A bar is drawn only when stderr is a terminal. In a log or a pipe a bar that is kept
(``leave=True``, tqdm's default: runs of a sweep, scenarios of ``reproduce``) writes one
plain line for each tenth of its total and after every :data:`LOG_INTERVAL` seconds
without one, and a last one when it ends, however it ends; a transient bar (``leave=False``) writes nothing. tqdm is then not even imported
(it is a few per cent of a short run's start-up, ``benchmarks/bench_startup.py``). Lines
written while a bar is shown go through :func:`write`, so that they do not break the bar.
"""
import sys
import time

#: Seconds between two progress lines in a log.
LOG_INTERVAL = 10.0


def _interactive():
    try:
        return sys.stderr.isatty()
    except (AttributeError, ValueError):     # replaced or closed stderr
        return False


class _Logged:
    """What :func:`bar` returns when stderr is no terminal: the part of tqdm's API we use,
    writing a few plain lines (``runs: 12/40 runs, failed=1``) instead of a bar."""

    def __init__(self, iterable=None, total=None, initial=0, desc="", unit="it", leave=True,
                 **options):
        self.iterable, self.total, self.n = iterable, total, initial
        self.desc, self.unit, self.leave = desc, unit, leave
        self.postfix, self.last, self._written = "", time.monotonic(), None
        self.step = total / 10 if total else None
        self.next = initial + self.step if self.step else None

    def __iter__(self):
        for item in self.iterable:
            yield item
            self.update()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self._line()
        return False

    def _line(self):
        total = "" if self.total is None else f"/{self.total:g}"
        line = f"{self.desc}: {self.n:g}{total} {self.unit}s{self.postfix}"
        if self.leave and line != self._written:
            write(line)
            self._written, self.last = line, time.monotonic()

    def update(self, n=1):
        self.n += n
        tenth = self.next is not None and self.n >= self.next
        if tenth or time.monotonic() - self.last >= LOG_INTERVAL:
            self._line()
            if tenth:
                while self.next <= self.n:
                    self.next += self.step

    def refresh(self):
        pass

    def set_postfix(self, **values):
        self.postfix = "".join(f", {k}={v}" for k, v in values.items())


def bar(**options):
    """A tqdm progress bar on stderr if stderr is a terminal, else a silent stand-in."""
    if not _interactive():
        return _Logged(**options)
    from tqdm import tqdm
    return tqdm(file=sys.stderr, **options)


def write(line):
    """Print ``line`` on stderr without breaking a bar that is being drawn."""
    if "tqdm" in sys.modules:
        sys.modules["tqdm"].tqdm.write(line, file=sys.stderr)
    else:
        print(line, file=sys.stderr)
