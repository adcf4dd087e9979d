"""Messages of the command line on stderr (stdout stays for data: tables, JSON, the report).

    con = Console(level=NORMAL)              # QUIET (--quiet), NORMAL, VERBOSE (--verbose)
    with con.stage("static solve"):
        ...                                  # "static solve ... done in 1.2 s"
    with con.stage("integrate") as st:
        st.update(0.4)                       # a fraction, drawn as a bar on a terminal
    con.warn("...")                          # "gearnet run: warning: ..."
    con.detail("...")                        # --verbose only

On a terminal a stage draws one self-overwriting line (its bar or elapsed time, redrawn a few
times a second by a small thread, so that a single long call such as the static solve still
shows that it is alive) and ends as "<stage> ... done in <t> s". Elsewhere (a pipe, a log file,
CI) a stage prints one line when it ends, and under --verbose a line each time its fraction
passes a tenth. A stage marked `shown=False` (the load of `info` or `modes`) prints only under
--verbose. Which lines are printed depends on what was done, never on how long it took (a loaded
machine prints the same lines as an idle one). --quiet prints warnings and errors only. Light
at import.
"""
from __future__ import annotations

import math
import sys
import threading
import time

QUIET, NORMAL, VERBOSE = 0, 1, 2
LIVE_DELAY = 0.3  # s before a terminal's live line appears (fast stages do not flicker)
REDRAW = 0.2  # s between redraws of the live line
LOG_STEPS = 10  # off a terminal, under --verbose: a progress line per tenth of a stage's fraction
BAR = 24


def _isatty(stream) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError, OSError):
        return False


def seconds(t: float) -> str:
    return f"{t:.2f} s" if t < 10 else f"{t:.1f} s" if t < 600 else f"{t / 60:.1f} min"


class Console:
    """Where the messages of one command go, at its verbosity."""

    def __init__(self, level: int = NORMAL, stream=None, tty: bool | None = None, prog: str = "gearnet"):
        self.level = level
        self.stream = sys.stderr if stream is None else stream
        self.tty = _isatty(self.stream) if tty is None else bool(tty)
        self.prog = prog
        self.lock = threading.RLock()
        self.live = ""  # the live line drawn now (terminal only)

    @property
    def quiet(self) -> bool:
        return self.level <= QUIET

    @property
    def verbose(self) -> bool:
        return self.level >= VERBOSE

    # --- plain lines ------------------------------------------------------------------------------
    def line(self, text: str) -> None:
        """One line on the stream, below a live line (which is redrawn after it)."""
        with self.lock:
            live = self.live
            self._clear()
            self._write(text + "\n")
            if live:
                self.draw(live)

    def info(self, text: str) -> None:
        if self.level >= NORMAL:
            self.line(text)

    def detail(self, text: str) -> None:
        if self.level >= VERBOSE:
            self.line(text)

    def warn(self, text: str) -> None:
        """A warning about the results (shown under --quiet too)."""
        self.line(f"{self.prog}: warning: {text}")

    def stage(self, name: str, shown: bool = True) -> "Stage":
        return Stage(self, name, shown)

    # --- the live line ----------------------------------------------------------------------------
    def draw(self, text: str) -> None:
        with self.lock:
            if self.tty and self.level >= NORMAL:
                self._write("\r" + text + "\033[K")
                self.live = text

    def _clear(self) -> None:
        if self.live:
            self._write("\r\033[K")
            self.live = ""

    def _write(self, text: str) -> None:
        try:
            self.stream.write(text)
            self.stream.flush()
        except (OSError, ValueError):  # a closed stderr: the messages are lost, the work goes on
            pass


class Stage:
    """One stage of a command, timed; a context manager (see Console)."""

    def __init__(self, console: Console, name: str, shown: bool = True):
        self.console, self.name, self.shown = console, name, shown
        self.fraction: float | None = None
        self.note = ""
        self.start = self.elapsed = 0.0
        self._done = threading.Event()
        self._thread = None
        self._logged = 0  # tenths of the fraction logged (off a terminal)

    def update(self, fraction: float | None = None, note: str | None = None) -> None:
        """Progress of the stage: a fraction in [0, 1] and/or a short note."""
        if fraction is not None:
            self.fraction = min(max(float(fraction), 0.0), 1.0)
            self._log_progress()
        if note is not None:
            self.note = note

    def _log_progress(self) -> None:
        """Off a terminal, under --verbose: a line each time the fraction passes a tenth (not
        the last: the stage's "done in" line says that)."""
        con = self.console
        if con.tty or not con.verbose or self.start == 0.0:
            return
        step = math.floor(self.fraction * LOG_STEPS + 1e-9)
        if step > self._logged and step < LOG_STEPS:
            self._logged = step
            con.line(f"{self.name} ... {100 * step // LOG_STEPS} % {seconds(time.perf_counter() - self.start)}"
                     f"{self._suffix()}")

    def progress(self, fraction, elapsed=None) -> None:
        """A progress(fraction, elapsed_s) callback (gearnet.analysis.simulate.run_rk4's)."""
        self.update(fraction)

    def __enter__(self) -> "Stage":
        self.start = time.perf_counter()
        con = self.console
        if con.level >= NORMAL and con.tty:
            self._thread = threading.Thread(target=self._tick, name=f"gearnet {self.name}", daemon=True)
            self._thread.start()
        return self

    def __exit__(self, exc_type, exc, tb) -> bool:
        self.elapsed = time.perf_counter() - self.start
        self._done.set()
        if self._thread is not None:
            self._thread.join()
        con = self.console
        with con.lock:
            con._clear()
            if exc_type is None and self._reported():
                con._write(f"{self.name} ... done in {seconds(self.elapsed)}{self._suffix()}\n")
        return False

    def _reported(self) -> bool:
        con = self.console
        return con.level >= VERBOSE or (con.level >= NORMAL and self.shown)

    def _suffix(self) -> str:
        return f" ({self.note})" if self.note else ""

    def _live_text(self, elapsed: float) -> str:
        f = self.fraction
        if f is None:
            return f"{self.name} ... {seconds(elapsed)}{self._suffix()}"
        filled = int(round(BAR * f))
        left = elapsed * (1 - f) / f if f > 0 else math.nan
        eta = f", {seconds(left)} left" if math.isfinite(left) and f < 1 else ""
        return f"{self.name} [{'#' * filled}{'.' * (BAR - filled)}] {100 * f:5.1f} %  {seconds(elapsed)}{eta}"

    def _tick(self) -> None:
        """The live line on a terminal (redrawn in place: what stays on the screen is the stage's
        last line, whatever the timing)."""
        con = self.console
        if self._done.wait(LIVE_DELAY):
            return
        while True:
            con.draw(self._live_text(time.perf_counter() - self.start))
            if self._done.wait(REDRAW):
                return
