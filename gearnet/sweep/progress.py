"""The sweep's progress: cases done, running and failed.

On a terminal one self-overwriting line, with a line of its own for each case that does not end
ok; elsewhere (a log file, a batch job) one line per finished case.
"""
from __future__ import annotations

import time


class Progress:
    def __init__(self, total: int, stream, tty: bool | None = None, width: int = 24):
        self.total, self.stream, self.width = total, stream, width
        self.tty = stream.isatty() if tty is None and hasattr(stream, "isatty") else bool(tty)
        self.counts = {"ok": 0, "diverged": 0, "failed": 0}
        self.running = 0
        self.start = time.perf_counter()
        self._drawn = 0.0

    @property
    def done(self) -> int:
        return sum(self.counts.values())

    def finished(self, row: dict) -> None:
        status = row.get("status", "failed")
        self.counts[status if status in self.counts else "failed"] += 1
        line = case_line(row, self.done, self.total)
        if self.tty:
            if status != "ok":
                self.stream.write("\r\033[K" + line + "\n")
            self.draw(force=True)
        else:
            self.stream.write(line + "\n")
            self.stream.flush()

    def set_running(self, running: int) -> None:
        self.running = running
        self.draw()

    def draw(self, force: bool = False) -> None:
        if not self.tty or (not force and time.perf_counter() - self._drawn < 0.25):
            return
        self._drawn = time.perf_counter()
        self.stream.write("\r\033[K" + self.summary())
        self.stream.flush()

    def summary(self) -> str:
        filled = int(round(self.width * self.done / self.total)) if self.total else self.width
        c, running = self.counts, min(self.running, self.total - self.done)
        return (f"[{'#' * filled}{'.' * (self.width - filled)}] {self.done}/{self.total} done "
                f"({c['ok']} ok, {c['diverged']} diverged, {c['failed']} failed), {running} running, "
                f"{_clock(time.perf_counter() - self.start)}")

    def close(self) -> None:
        if self.tty:
            self.draw(force=True)
            self.stream.write("\n")
            self.stream.flush()


def case_line(row: dict, done: int, total: int) -> str:
    head = f"[{done}/{total}] case {row.get('case')} ({row.get('label')}): {row.get('status')}"
    if row.get("status") == "ok":
        return (f"{head}, {row.get('simulated_time', 0):.6g} s simulated in {row.get('wall_time', 0):.3g} s "
                f"(real-time factor {row.get('rtf', 0):.3g})")
    return f"{head}: {row.get('error', '')}"


def _clock(seconds: float) -> str:
    m, s = divmod(int(seconds), 60)
    h, m = divmod(m, 60)
    return f"{h}:{m:02d}:{s:02d}"
