"""The harness and the rule the fuzz tests of tests/e2e share (imported as `from fuzz_rules import
...`: pytest puts this folder, which has no __init__.py, on sys.path as it does tests/ for
tests/conftest.py).

The rule: every case ends with exit 0 or exit 2, exit 2 with a message, every line on stderr
located (what "located" means is the test's), none over 600 characters, no traceback, no Python
warning, no case over TIME_LIMIT s of CPU (WALL_LIMIT on the clock) and none that takes
MEMORY_LIMIT bytes. The case count comes from GEARNET_FUZZ_CASES (small by default, 500 in CI);
the cases are derandomized and the example database is off, so a failure in CI is the same failure
here.
"""
from __future__ import annotations

import contextlib
import io
import os
import re
import resource
import signal
import warnings
from dataclasses import dataclass, field

from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

from gearnet.cli import main

TIME_LIMIT = 10  # s of CPU per case: a hang spins; a loaded machine stretches the wall clock, not the CPU time
WALL_LIMIT = 300  # s per case on the wall clock: a case that blocks without spinning
MEMORY_LIMIT = 1 << 30  # bytes per case
MESSAGE_MAX = 600  # characters of one stderr line
# file:line: key: message (a key with spaces quoted)
FILE_LINE = re.compile(r"^([^:]+):\d+: (?:[^\s']|'[^']*')+: .+")
# An alias bomb: 9**9 lols from 80 of text.
BOMB = "l0: &l0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n" + "".join(
    f"l{i}: &l{i} [{', '.join([f'*l{i - 1}'] * 9)}]\n" for i in range(1, 9))


def fuzz_cases(default: int) -> int:
    """GEARNET_FUZZ_CASES, or `default` when it is not set."""
    return int(os.environ.get("GEARNET_FUZZ_CASES", str(default)))


def fuzz_settings(cases: int):
    """hypothesis' settings of a fuzz test of `cases` examples: derandomized, no database."""
    return settings(max_examples=cases, derandomize=True, database=None, deadline=None, print_blob=True,
                    suppress_health_check=list(HealthCheck))


def pick_from(data):
    """pick(n): an integer in [0, n) drawn from hypothesis' `data`."""
    return lambda n: data.draw(st.integers(0, max(n - 1, 0)), label="choice")


class CaseTimeout(BaseException):
    """Raised by the alarm inside a case that runs too long (a BaseException: no `except
    Exception` in gearnet can swallow it)."""


@contextlib.contextmanager
def time_bound(error=CaseTimeout, cpu=TIME_LIMIT, wall=WALL_LIMIT):
    """The body within `cpu` s of this process's CPU time and `wall` s on the clock, else `error`:
    CPU time, so that a case's verdict never depends on how busy the machine is (issue 15)."""
    def alarm(signum, frame):
        raise error(f"a case took over {cpu} s of CPU" if signum == signal.SIGPROF else f"over {wall} s")
    old = signal.signal(signal.SIGPROF, alarm), signal.signal(signal.SIGALRM, alarm)
    # repeating: a signal that lands in a callback whose exceptions are ignored (the garbage
    # collector's) fires again a second later
    signal.setitimer(signal.ITIMER_PROF, cpu, 1.0)
    signal.setitimer(signal.ITIMER_REAL, wall, 1.0)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0)
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGPROF, old[0])
        signal.signal(signal.SIGALRM, old[1])


def _rss() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


@dataclass
class Case:
    """What one bounded case left: exit code, output, peak bytes over the start, warnings."""
    code: int | None = None
    out: str = ""
    err: str = ""
    peak: int = 0
    caught: list = field(default_factory=list)

    @property
    def lines(self) -> list:
        return self.err.splitlines()


@contextlib.contextmanager
def bounded():
    """The body within TIME_LIMIT, its warnings recorded; the Case's peak set on the way out."""
    case = Case()
    start = _rss()
    try:
        with time_bound(), warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            case.caught = caught
            yield case
    finally:
        case.peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024 - start


def bounded_cli(*argv) -> Case:
    """`gearnet ARGV` in this process, bounded, its stdout and stderr captured."""
    out, err = io.StringIO(), io.StringIO()
    with bounded() as case, contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        case.code = main([str(a) for a in argv])
    case.out, case.err = out.getvalue(), err.getvalue()
    return case


def check_ending(case: Case) -> None:
    """Exit 0 or 2, exit 2 with a message, no traceback, no warning, within the memory bound."""
    assert case.code in (0, 2), f"exit {case.code}\n{case.err}"
    assert "Traceback" not in case.err, case.err
    assert case.code == 0 or case.err.strip(), "exit 2 without a message"
    check_silent(case)


def check_silent(case: Case) -> None:
    """No Python warning, within the memory bound."""
    caught = case.caught
    assert not caught, "warnings: " + "; ".join(f"{w.category.__name__}: {w.message}" for w in caught[:3])
    assert case.peak < MEMORY_LIMIT, f"{case.peak / 1e9:.2f} GB in one case"


def check_lines(lines, located, what: str = "not located") -> None:
    """Every line located (`located(line)` true) and under MESSAGE_MAX characters."""
    for line in lines:
        assert located(line), f"{what}: {line!r}"
        assert len(line) < MESSAGE_MAX, f"a message of {len(line)} characters: {line[:200]!r}..."


def check_rule(case: Case, located, what: str = "not located") -> None:
    """The whole rule: check_ending, and every stderr line located."""
    check_ending(case)
    check_lines(case.lines, located, what)


# --- mutations of YAML trees and texts, shared by the fuzz tests of files ------------------------

def tree_paths(node, path=()):
    """Every (path, value) of a plain YAML tree, the root included."""
    yield path, node
    if isinstance(node, dict):
        for key, value in node.items():
            yield from tree_paths(value, path + (key,))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            yield from tree_paths(value, path + (i,))


def parent_of(tree, path):
    """The node holding the last step of `path`."""
    node = tree
    for step in path[:-1]:
        node = node[step]
    return node


def mutate_lines(text, op, pick, bomb=None):
    """One line mutation of `text`; "bomb" calls bomb(lines, pick) (by default a BOMB on top)."""
    lines = text.splitlines(keepends=True) or ["\n"]
    i, j = pick(len(lines)), pick(len(lines))
    if op == "delete_line":
        del lines[i]
    elif op == "duplicate_line":  # a duplicate key, most of the time
        lines.insert(i, lines[i])
    elif op == "swap_lines":
        lines[i], lines[j] = lines[j], lines[i]
    elif op == "indent":
        lines[i] = " " + lines[i]
    elif op == "cut":
        lines = lines[:i]
    elif op == "bomb":
        if bomb is None:
            lines.insert(0, BOMB)
        else:
            bomb(lines, pick)
    return "".join(lines)
