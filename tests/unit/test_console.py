"""gearnet.cli.console: stage lines off a terminal, a self-overwriting line on one, the levels;
gearnet.cli.stages: the first numba compile is announced."""
from __future__ import annotations

import io
import time

import pytest

from gearnet.cli import console as console_module
from gearnet.cli.console import NORMAL, QUIET, VERBOSE, Console
from gearnet.cli.stages import COMPILE_MESSAGE, announce_compiles


def test_one_line_per_stage_off_a_terminal():
    out = io.StringIO()
    con = Console(NORMAL, out, tty=False)
    with con.stage("static solve") as st:
        st.update(note="load imbalance 1e-06")
    with con.stage("load", shown=False):  # fast and not shown: silent
        pass
    con.detail("only with --verbose")
    lines = out.getvalue().splitlines()
    assert len(lines) == 1
    assert lines[0].startswith("static solve ... done in ") and lines[0].endswith(" s (load imbalance 1e-06)")
    assert "\r" not in out.getvalue()


class SlowClock:
    """A perf_counter whose every reading is an hour after the last: a stage that looks as slow
    as a loaded machine can make it."""

    def __init__(self):
        self.now = 0.0

    def __call__(self):
        self.now += 3600.0
        return self.now


@pytest.mark.parametrize("level, printed", [(NORMAL, ""), (VERBOSE, "load ... done in 60.0 min\n")])
def test_a_hidden_stage_stays_hidden_however_long(monkeypatch, level, printed):
    # Issue 15: "load ... done in 2.12 s" reached a closed pipe's stderr when the machine was slow.
    monkeypatch.setattr(console_module.time, "perf_counter", SlowClock())
    out = io.StringIO()
    con = Console(level, out, tty=False)
    with con.stage("load", shown=False):
        pass
    assert out.getvalue() == printed


@pytest.mark.parametrize("level", [NORMAL, VERBOSE])
def test_progress_off_a_terminal_follows_the_fraction_not_the_clock(monkeypatch, level):
    monkeypatch.setattr(console_module.time, "perf_counter", SlowClock())
    out = io.StringIO()
    con = Console(level, out, tty=False)
    with con.stage("integrate") as st:
        for k in range(1, 41):
            st.update(k / 40)
    lines = out.getvalue().splitlines()
    assert lines[-1].startswith("integrate ... done in")
    if level == NORMAL:
        assert len(lines) == 1
    else:  # one line per tenth passed, 10 % to 90 %
        assert [ln.split(" %")[0] for ln in lines[:-1]] == [f"integrate ... {p}" for p in range(10, 100, 10)]


def test_terminal_draws_a_self_overwriting_line(monkeypatch):
    monkeypatch.setattr(console_module, "LIVE_DELAY", 0.0)
    monkeypatch.setattr(console_module, "REDRAW", 0.01)
    out = io.StringIO()
    con = Console(NORMAL, out, tty=True)
    with con.stage("integrate") as st:
        for f in (0.25, 0.5, 1.0):
            st.update(f)
            time.sleep(0.05)
        con.warn("a message while the bar is drawn")
        time.sleep(0.03)
    text = out.getvalue()
    assert "\rintegrate [" in text and "%" in text  # the bar, redrawn in place
    assert "gearnet: warning: a message while the bar is drawn\n" in text
    assert text.endswith("\n") and text.rsplit("\r\033[K", 1)[1].startswith("integrate ... done in")


def test_an_interrupted_stage_clears_its_line(monkeypatch):
    monkeypatch.setattr(console_module, "LIVE_DELAY", 0.0)
    out = io.StringIO()
    con = Console(NORMAL, out, tty=True)
    with pytest.raises(RuntimeError):
        with con.stage("static solve"):
            time.sleep(0.05)
            raise RuntimeError
    assert "done" not in out.getvalue() and out.getvalue().endswith("\r\033[K")


@pytest.mark.parametrize("level, lines", [(QUIET, ["gearnet: warning: w"]),
                                          (NORMAL, ["i", "gearnet: warning: w", "stage ... done in"]),
                                          (VERBOSE, ["i", "d", "gearnet: warning: w", "stage ... done in",
                                                     "hidden ... done in"])])
def test_levels(level, lines):
    out = io.StringIO()
    con = Console(level, out, tty=False)
    con.info("i")
    con.detail("d")
    con.warn("w")
    with con.stage("stage"):
        pass
    with con.stage("hidden", shown=False):
        pass
    got = out.getvalue().splitlines()
    assert len(got) == len(lines) and all(g.startswith(w) for g, w in zip(got, lines)), got


def test_the_first_compile_is_announced_once():
    import numba

    out = io.StringIO()
    con = Console(NORMAL, out, tty=False)
    with announce_compiles(con):
        f = numba.njit(lambda x: x + 1)  # new, uncached: numba compiles on the first call
        g = numba.njit(lambda x: x * 2)
        assert f(1) == 2 and g(2) == 4 and f(3) == 4
    assert con.compile_events
    assert out.getvalue() == COMPILE_MESSAGE + "\n"
    out.truncate(0)
    with announce_compiles(con):
        f(5)  # compiled already: silent
    assert out.getvalue().strip("\x00") == ""
