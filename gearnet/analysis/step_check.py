"""Is the RK4 step fine enough? An estimate of the step error before a run, and the step to use.

    check = check_step(model.compiled, model.initial_state(), dt, output_dt, window_for(model))
    check.error, check.worst_dof, check.order, check.recommended_dt

The compiled RK4 (gearnet.analysis.simulate.run_rk4) integrates a short window from the run's own
initial state three times, at dt, dt/2 and dt/4, and compares them at every step of dt. The
measure is the one a user reads off a spectrum or an RMS: for each DOF, the vibration about its
mean over the window, x - mean(x); the error of one solution against another is
RMS(x_a - x_b) / RMS(x_b), and the step error is the worst over the DOFs (DOFs whose vibration is
below FLOOR times the largest of their kind, translations or rotations, are not judged: a fixed
or round-off-level DOF has no relative error worth the name).

Richardson: with e(h) ~ C h^p, the difference D1 of the dt and dt/2 solutions is
e(dt) (1 - 2^-p), so e(dt) = D1 / (1 - 2^-p); the observed order p = log2(D1 / D2) comes from the
difference D2 of dt/2 and dt/4. It is measured, not assumed: on the bundled wind turbine gearbox
it is 2.6 to 3.8 (not RK4's 4, because the smoothed rectangular mesh stiffness, the tabulated
stiffness and the contact laws with clearance are not smooth in time). A value outside
[ORDER_MIN, 4], or one that the noise of tiny differences makes meaningless, gives ORDER_FALLBACK
(2, the cautious side: a lower order recommends a smaller step). The recommended step is the
largest output_dt / k (k = 1, 2, ...) whose predicted error e(dt) (h / dt)^p meets the target,
at most GROWTH times dt (the estimate is not trusted far above the steps it measured).

The window holds MESH_PERIODS periods of the highest mesh frequency, at least WINDOW_MIN, and
never more than the run. It costs 7 windows at dt; `gearnet run` does it by default when that
is at most CHEAP of the run. What a short window cannot see: an error that grows later in a long
run (a back-side impact or a bearing losing contact that the coarser step meets at another time)
is not in the estimate, which is that of the window's dynamics.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .simulate import run_rk4

TARGET = 0.01  # relative RMS error of the vibration that a step must meet
WINDOW_MIN = 0.01  # s
MESH_PERIODS = 10  # periods of the highest mesh frequency in the window
FLOOR = 1e-6  # a DOF vibrating less than FLOOR x the largest of its kind is not judged
ORDER_MIN, ORDER_MAX, ORDER_FALLBACK = 1.0, 4.0, 2.0
GROWTH = 2.0  # the recommended step is at most GROWTH x the checked one
CHEAP = 0.15  # by default the check runs when it costs at most this fraction of the run
RUNS = 1 + 2 + 4  # cost of a check in windows at dt (dt, dt/2, dt/4)
MAX_HALVINGS = 4  # a step that diverges in the window is checked again at dt/2, up to this often
STABILITY = 2.5  # RK4 is stable for omega dt up to 2.78 (2.83 undamped); with a margin


@dataclass(frozen=True)
class StepCheck:
    dt: float  # the step checked, s
    output_dt: float
    window: float  # s of integration from the initial state
    error: float  # estimated relative RMS error of the vibration at dt (inf: diverged)
    worst_dof: str  # the DOF of that error
    order: float  # observed order p (or ORDER_FALLBACK)
    order_measured: bool
    recommended_dt: float  # largest output_dt / k predicted to meet the target
    recommended_error: float  # its predicted error
    differences: tuple = ()  # (D1, D2): relative RMS differences dt vs dt/2, dt/2 vs dt/4
    diverged: bool = False  # dt diverged inside the window (the numbers are of a smaller step)
    checked_dt: float = 0.0  # the step whose numbers these are (dt, or dt / 2^k after a divergence)
    target: float = TARGET

    @property
    def ok(self) -> bool:
        return self.error <= self.target

    def summary(self) -> str:
        """One line: the estimate and, when it misses the target, the step to use."""
        if self.diverged:
            head = f"dt {self.dt:g} s diverges within the first {self.window:g} s"
            if not self.differences:
                return f"{head}; use --dt {self.recommended_dt:.6g} s or less (RK4's stability limit)"
        else:
            head = (f"estimated error {percent(self.error)} at dt {self.dt:g} s "
                    f"(worst DOF {self.worst_dof}; target {percent(self.target)})")
        if self.ok:
            return head
        return (f"{head}; use --dt {self.recommended_dt:.6g} s (output_dt / {self.k}, estimated "
                f"{percent(self.recommended_error)})")

    @property
    def _worst(self) -> str:
        return f"worst DOF {self.worst_dof}" if self.worst_dof else "no DOF vibrates in the window"

    @property
    def k(self) -> int:
        return int(round(self.output_dt / self.recommended_dt))

    def lines(self) -> list:
        """What `gearnet run --check-step` prints."""
        if self.diverged and not self.differences:
            return [f"step check: {self.summary()}"]
        d1, d2 = (tuple(self.differences) + (math.nan, math.nan))[:2]
        order = f"{self.order:.2f}" if self.order_measured else f"{self.order:g} (assumed: not measurable here)"
        h = self.checked_dt
        out = [f"step check: the first {self.window:g} s from the initial state at dt, dt/2 and dt/4, dt = {h:g} s"]
        if self.diverged:
            out.append(f"dt {self.dt:g} s diverges within the window: the numbers below are of dt = {h:g} s")
        out += [f"difference dt vs dt/2:   {percent(d1)} (relative RMS of the vibration about each DOF's mean, "
                f"worst DOF)",
                f"difference dt/2 vs dt/4: {percent(d2)}",
                f"observed order:          {order}",
                f"estimated error at dt:   {percent(self.error_checked)} ({self._worst}; Richardson)"
                + (f"; at {self.dt:g} s: diverges" if self.diverged else ""),
                f"target:                  {percent(self.target)}: {'met' if self.ok else 'NOT met'}",
                f"recommended dt:          {self.recommended_dt:.6g} s (output_dt / {self.k}; "
                f"estimated {percent(self.recommended_error)})"]
        return out

    @property
    def error_checked(self) -> float:
        """The estimate at checked_dt (= error unless dt diverged)."""
        d1 = self.differences[0] if self.differences else math.nan
        return d1 / (1 - 2.0 ** -self.order)


def percent(x: float) -> str:
    if not math.isfinite(x):
        return "inf %" if x > 0 else "n/a"
    return f"{100 * x:.2g} %" if x < 0.1 else f"{100 * x:.0f} %"


def window_for(mesh_frequencies, t_end: float | None = None) -> float:
    """The check's window, s: MESH_PERIODS periods of the highest mesh frequency (Hz), at least
    WINDOW_MIN, at most t_end."""
    f = max((abs(float(x)) for x in mesh_frequencies), default=0.0)
    w = max(WINDOW_MIN, MESH_PERIODS / f) if f > 0 else WINDOW_MIN
    return min(w, t_end) if t_end else w


def relative_cost(window: float, t_end: float) -> float:
    """The check's integration steps over the run's (both at dt)."""
    return RUNS * window / t_end


def vibration_error(a: np.ndarray, ref: np.ndarray, dof_names) -> tuple:
    """(worst relative RMS of a's vibration about its mean against ref's, that DOF's index; -1
    when no DOF vibrates)."""
    x = a - a.mean(axis=0)
    r = ref - ref.mean(axis=0)
    size = np.sqrt(np.mean(r * r, axis=0))
    diff = np.sqrt(np.mean((x - r) ** 2, axis=0))
    rotation = np.array([n.endswith(".theta") for n in dof_names])
    judged = np.zeros(len(size), dtype=bool)
    for kind in (rotation, ~rotation):
        if kind.any():
            judged |= kind & (size > FLOOR * size[kind].max()) & (size > 0)
    if not judged.any():
        return 0.0, -1  # nothing vibrates: nothing to judge
    rel = np.zeros(len(size))
    rel[judged] = diff[judged] / size[judged]
    j = int(np.argmax(rel))
    return float(rel[j]), j


def _solutions(cm, y0, window, dt):
    """q at every step of dt over the window from runs at dt, dt/2, dt/4; None if one diverged."""
    n = len(cm.dof_names)
    out = []
    for split in (1, 2, 4):
        _, Y, status = run_rk4(cm, y0, window, dt / split, dt)
        if status != "ok" or not np.all(np.isfinite(Y)):
            return None
        out.append(Y[:, :n])
    return out


def _order(d1: float, d2: float) -> tuple:
    """(p, measured?) from the differences of successive halvings."""
    if d1 > 0 and d2 > 0 and d1 > 1e-12:
        p = math.log2(d1 / d2)
        if ORDER_MIN <= p <= ORDER_MAX:
            return p, True
    return ORDER_FALLBACK, False


def recommend(dt, error, order, output_dt, target=TARGET) -> tuple:
    """(largest output_dt / k predicted to meet the target, its predicted error)."""
    limit = GROWTH * dt if error <= 0 else min(GROWTH * dt, dt * (target / error) ** (1 / order))
    k = max(1, math.ceil(output_dt / limit * (1 - 1e-9)))
    h = output_dt / k
    return h, error * (h / dt) ** order


def stable_step(omega_max: float | None) -> float | None:
    """RK4's step limit for the highest natural frequency (rad/s), with a margin; None if unknown."""
    return STABILITY / omega_max if omega_max and omega_max > 0 else None


def check_step(cm, y0, dt, output_dt, window, target=TARGET, omega_max=None, follow=True) -> StepCheck:
    """The step error of a run at dt from y0 (see the module's text).

    A dt that diverges inside the window is reported (error inf). With `follow`, the check goes on
    at a stable step (below RK4's limit for omega_max, the highest natural frequency in rad/s,
    when given; else halving, at most MAX_HALVINGS times) to recommend one; without it the
    recommendation is that stability limit alone (cheap: the divergence shows within a few steps).
    """
    y0 = np.asarray(y0, dtype=float)
    names = list(cm.dof_names)
    h, limit = dt, stable_step(omega_max)
    for attempt in range(MAX_HALVINGS + 1):
        steps = max(2, int(round(window / h)))
        sols = _solutions(cm, y0, steps * h, h)
        if sols is not None:
            break
        if not follow:
            rec = output_dt / math.ceil(output_dt / min(dt / 2, limit or dt / 2) * (1 - 1e-9))
            return StepCheck(dt=dt, output_dt=output_dt, window=steps * h, error=math.inf, worst_dof="",
                             order=math.nan, order_measured=False, recommended_dt=rec, recommended_error=math.nan,
                             diverged=True, checked_dt=dt, target=target)
        h = min(h / 2, limit) if attempt == 0 and limit else h / 2
    else:
        raise ValueError(f"step check: dt {dt:g} s diverges within {window:g} s of the start, and so do "
                         f"smaller steps down to {h * 2:g} s")
    d1, j = vibration_error(sols[0], sols[1], names)
    d2, _ = vibration_error(sols[1], sols[2], names)
    order, measured = _order(d1, d2)
    error_h = d1 / (1 - 2.0 ** -order)
    diverged = h != dt
    rec, rec_error = recommend(h, error_h, order, output_dt, target)
    return StepCheck(dt=dt, output_dt=output_dt, window=steps * h, error=math.inf if diverged else error_h,
                     worst_dof=names[j] if j >= 0 else "", order=order, order_measured=measured,
                     recommended_dt=rec, recommended_error=rec_error, differences=(d1, d2), diverged=diverged,
                     checked_dt=h, target=target)
