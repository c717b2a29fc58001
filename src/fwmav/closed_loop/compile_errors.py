"""A closed loop that does not compile, explained in the user's terms.

numba's typing errors nest: the call it could not type, then every candidate it tried and
why each failed, then each compiled function that called it, down to the generated loop
(:mod:`.templates`). The part a user can act on is the first level: the function, the
types it was given, and the line of the user's file that called it. :func:`explain` keeps
that part whole (candidates' inner details and the generated loop's frames dropped), adds
the user's file and line where numba gave none (an undefined name), and a hint chosen by
what went wrong.
"""
import inspect
import linecache
import re
from pathlib import Path

_ADDRESS = re.compile(r" at 0x[0-9a-f]+")
_TYPING_AT = re.compile(r"^During: typing of .* at (.+) \((\d+)\)$")
_NAME = re.compile(r"NameError: name '(\w+)' is not defined|"
                   r"Untyped global name '(\w+)'")
SUPPORTED = "https://numba.readthedocs.io/en/stable/reference/numpysupported.html"

#: (a pattern of numba's message, the hint it calls for), first match wins
HINTS = (
    (r"NameError: name",
     "the law uses a name its file does not define; a compiled law reads only its "
     "arguments, its module's constants and functions it imports"),
    (r"Untyped global name .*function",
     "a compiled law can call only compiled functions: decorate the function it calls "
     "with @fwmav.components.compiled"),
    (r"Untyped global name",
     "a compiled law reads a module constant only if it is a number, a tuple or a NumPy "
     "array, fixed when the loop compiles"),
    (r"tuple index out of range|failed to unpack|cannot unify|UniTuple|Tuple\(",
     "{who} must return two 3-tuples of floats (the torque or force and its disturbance "
     "estimate; docs/extending.md, 'The contract of an attitude controller')"),
    (r"No implementation of function",
     f"numba has no version of this function for these argument types; what it supports: "
     f"{SUPPORTED}"),
    (r"Unknown attribute|has no attribute",
     f"numba does not support this attribute or method here; what it supports: {SUPPORTED}"),
)
DEFAULT_HINT = ("a compiled law may use the NumPy and Python that numba supports "
                f"({SUPPORTED}); docs/extending.md, 'What the contract does not enforce'")


def explain(exc, laws):
    """The text of numba's error ``exc`` for a user: numba's first level whole, the
    user's file and line, and a hint. ``laws``: the users' compiled laws of the loop
    (numba dispatchers, or Python functions), to find a name numba could not."""
    lines = [_ADDRESS.sub("", line.rstrip()) for line in str(exc).splitlines()]
    lines = [line for line in lines if line.strip()
             and not line.startswith(("Failed in ", "During: Pass "))
             and "<source elided>" not in line]
    kept, location = _first_level(lines)
    text = "\n".join(kept)
    if location is None:
        location = _find_name(text, laws)
        if location:
            kept.append(location)
    hint = next((h for pattern, h in HINTS if re.search(pattern, text)), DEFAULT_HINT)
    return "\n".join(kept + [f"hint: {hint.format(who=_caller(str(exc)))}"])


def _caller(message):
    """Whose update the generated loop was calling where numba failed ("an update" if the
    message does not show it): ``torque, d_hat = attitude_update(`` in the loop's source."""
    match = re.search(r"=\s*(attitude|position)_update\(", message)
    return f"the {match.group(1)} controller's update" if match else "an update"


def _first_level(lines):
    """numba's lines down to the block that shows the user's line (``(lines, location)``),
    or its top-level lines (and None) if no frame is in a user's file."""
    top = [line for line in lines
           if not line.startswith(("  ", " - Of which", " Overload ", "There are "))]
    for i, line in enumerate(top):
        match = _TYPING_AT.match(line)
        if match and is_user_file(match.group(1)):
            path, number = match.group(1), int(match.group(2))
            source = linecache.getline(path, number).strip()
            where = f'  File "{path}", line {number}' + (f"\n    {source}" if source else "")
            head = [x for x in top[:i] if not x.startswith("During: ")]
            return head + [where], where
    head = []
    for line in top:
        if line.startswith(("During: ", "File ")):
            break
        head.append(line)
    return head or top[:1], None


def _find_name(text, laws):
    """Where a law uses the name an undefined-name error names: ``File …, line …``."""
    match = _NAME.search(text)
    if not match:
        return None
    name = match.group(1) or match.group(2)
    for law in laws:
        function = getattr(law, "py_func", law)
        try:
            source, first = inspect.getsourcelines(function)
            path = inspect.getsourcefile(function)
        except (OSError, TypeError):
            continue
        for offset, line in enumerate(source):
            if re.search(rf"\b{re.escape(name)}\b", line) and not line.lstrip().startswith("def "):
                return f'  File "{path}", line {first + offset}, in {function.__name__}\n' \
                       f"    {line.strip()}"
    return None


def is_user_file(path):
    """True for a file of the user's: not fwmav's, not an installed package's or Python's,
    not a loop fwmav generated (in its cache)."""
    from .. import cache
    from .faults import library_file
    return not library_file(path) and not Path(path).resolve().is_relative_to(
        Path(cache.root()).resolve())
