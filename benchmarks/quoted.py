"""What the docs quote for a benchmark's measurement, printed beside it.

Each benchmark names the cell of the table in which a doc quotes its result (the file, the
row's first cell, the column's header); :func:`quote` reads it, so that a run prints the
number it measured next to the one the docs give, and a drift shows at once.
"""
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def quote(path, row, column):
    """The text of the cell of ``column`` (a header) in the row whose first cell is ``row``,
    of the first table of ``path`` (from the repository's root) that has both; a note
    saying it is missing otherwise."""
    lines = (ROOT / path).read_text().splitlines()
    header = None
    for line in lines:
        if not line.startswith("|"):
            header = None
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if header is None:
            header = cells
            continue
        if cells[0] == row and column in header:
            return cells[header.index(column)]
    return f"(no cell {row!r} / {column!r} in {path})"


def beside(measured, path, row, column):
    """``measured`` followed by what ``path`` quotes for it."""
    return f"{measured}   ({path} quotes {quote(path, row, column)})"
