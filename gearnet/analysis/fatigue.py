"""Fatigue of a run's loads: rainflow cycles, damage-equivalent loads (DEL) and the load duration
distribution (LDD) of the shaft torques, over the analysed window, chunk by chunk.

Analysis only (numpy, numba, the `rainflow` library): no Rerun, no command line. The report, the
recording and `gearnet life` read the plain result objects below.

Which loads (`load_channels`, gearnet.analysis.fatigue_loads, named as in the catalogue,
gearnet.output.channels): those the components declare for fatigue (ChannelSpec.fatigue, .radial):

    <mesh>.force        N     every mesh force                          kind "mesh force"
    <connector>.T       N m   every Shaft and TorsionalCoupling torque  kind "shaft torque"
    <connector>.Fr      N     every Bearing and RollingBearing with x   kind "bearing radial load"
                              and y columns: sqrt(Fx^2 + Fy^2), derived
    <any>               its   a channel a new type declares for fatigue its declared kind

Public API (loads in their SI unit, time in s, speeds in rad/s):

    rainflow_cycles(series, gate=DEFAULT_GATE) -> Cycles    # ASTM E1049-85 5.4.4 of a whole series
    Cycles(ranges, means, counts)                           # counts 1.0 (full) or 0.5 (half cycle)
        .total, .damage_sum(m), .max_range
    damage_equivalent_load(cycles, m, n_ref) -> float
    damage_equivalent_loads(cycles, exponents=(3, 5, 8, 10), n_ref) -> {m: DEL}
    equivalent_cycles(duration, frequency=1.0) -> n_ref     # the default N_ref: 1 Hz x duration
    rescale_del(del_value, m, n_ref_from, n_ref_to) -> DEL at another N_ref
    TurningPoints(gate).add(chunk) ... .points(), .cycles()  # streamed reversals, then the count
    turning_points(series, gate) -> ndarray
    LoadDuration(max_bins=128).add(time, torque, speed) ... .result() -> LoadDurationDistribution
    load_duration(time, torque, speed, max_bins=128) -> LoadDurationDistribution
        .edges (N m), .levels (bin centres, N m), .time (s), .revolutions (1), .bin_width (N m)
    load_channels(results, info=None) -> [LoadChannel(name, kind, unit, connector, body)]
    FatigueSink(t_from, channels=None, exponents=(3, 5, 8, 10), n_ref=None, gate=DEFAULT_GATE,
                ldd_bins=128, keep_cycles=False)            # a Sink: open, write chunks, close
        .close(status) -> FatigueResult
    fatigue_of(results, t_from=None, **same options) -> FatigueResult   # whole Results at once
    FatigueResult: t_from, t_start, t_end, duration (s), samples, exponents, n_ref, n_ref_rule, gate,
        status, channels {name: ChannelFatigue}, .to_dict()
    ChannelFatigue: name, kind, unit, damage_equivalent_loads {m: DEL at n_ref}, n_ref, cycles
        (the count, half cycles 0.5), turning_points, max_range, load_duration (LoadDuration-
        Distribution for torques declared load_duration: the shaft torques; else None),
        rainflow (Cycles when keep_cycles, else None),
        .damage_equivalent_load(m, n_ref=None)

Conventions:

- Rainflow counting is ASTM E1049-85 (2011), section 5.4.4 (the three-point method with the
  starting point): a range that contains the starting point, and every range left at the end,
  counts as a half cycle, 0.5. `rainflow` (PyPI, by iamlikeme, MIT) does the counting. Chosen
  because it implements exactly that section, half cycles included, with a cycle's range and
  mean, has no dependencies (pure Python, one module of 200 lines), is marked production/stable
  on PyPI and packaged on conda-forge; it counts 840,000 turning points (600 s of a 700 Hz mesh
  force) in 0.5 s here. fatpack (ISC, numpy) was the alternative: it counts with the
  four-point method, leaves the residue to the caller and classifies the loads into 64 classes
  by default, so its counts are not the standard's half cycles without more code of ours.
  The library counts a whole sequence; a streamed run (FatigueSink) counts its turning points as
  they come with the same three-point rules on the residue (StreamingRainflow: a few dozen
  points held, each closed cycle added to the damage sums), equal to the library's count of the
  kept points (tests), unless keep_cycles asks for the cycles themselves.
- DEL(m) = (sum_i n_i S_i^m / N_ref)^(1/m): the constant range that, repeated N_ref times, does
  the damage of the counted cycles by Miner's rule on an S-N curve of slope m. The default N_ref
  is the 1 Hz equivalent, N_ref = 1 Hz x the window's duration (`n_ref=None`), so that a
  stationary load's DEL does not grow with the window's length and windows of any length
  compare; `n_ref=1e7` (or any count) states a fixed reference instead, and `rescale_del` /
  `ChannelFatigue.damage_equivalent_load(m, n_ref)` move between the two:
  DEL_2 = DEL_1 (N_1 / N_2)^(1/m). Default exponents m = 3, 5, 8, 10.
- The gate: a reversal is kept only once the load has moved back from it by more than `gate`
  times the load's running range (max - min of its samples so far); default 1e-4. It drops the
  numerical chatter of a near-constant load (a lightly loaded bearing's Fr), which would
  otherwise make every sample a turning point, and with it only cycles below 1e-4 of the largest
  range: at m = 3, 12 million such cycles (one per sample of a 600 s run) do 1.2e-5 of one
  largest cycle's damage. `gate=0` keeps every reversal: the library's own reversals of the
  whole series. The gate is a state machine fed sample by sample, so that chunks of any size
  give the same turning points as the whole series, exactly; numba compiles it (it is
  sequential). Plateaus count once; the first sample and the last excursion's extreme (with
  gate 0: the last sample) are turning points, as in ASTM E1049-85; non-finite samples are
  skipped.
- The LDD of a torque: each interval between consecutive samples counts at the level of its
  mean torque, its duration towards "time at level" and |omega| dt / (2 pi) (the mean of its
  ends' |omega|) towards "revolutions at level", as IEC 61400-4:2012 uses a load duration
  distribution for gear rating (time or revolutions per torque bin). Over a window the times sum
  to its duration and the revolutions to the trapezoidal integral of |omega| / (2 pi).
  The shaft speed omega is its first body's nominal speed plus that body's theta velocity when
  the run recorded velocities, else the nominal speed. Bins: width 2^k N m anchored at 0, the
  smallest width whose bins from the window's lowest to its highest level number at most
  `max_bins` (default 128, so 65 to 128 bins unless the torque is constant to 1e-10). The
  width grows as the levels spread (adjacent bins merge in pairs, exactly, as the edges are
  aligned), so a stream of chunks gives the bins of the whole window without knowing its range
  up front.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numba as nb
import numpy as np

from ..output.channels import select
from ..output.sink import Sink
from .fatigue_loads import BEARING_RADIAL, MESH_FORCE, SHAFT_TORQUE, LoadChannel, load_channels  # noqa: F401

DEFAULT_EXPONENTS = (3.0, 5.0, 8.0, 10.0)
WOEHLER_RANGE = (1.0, 30.0)  # S-N slopes: welded steel 3 to 5, gears (ISO 6336) and composites to ~15
EQUIVALENT_FREQUENCY = 1.0  # Hz: the default N_ref is this times the window's duration
DEFAULT_GATE = 1e-4  # of the running range
DEFAULT_LDD_BINS = 128
FINEST_BIN = 2.0 ** -40  # of the largest |level|: the LDD width of a constant torque



# --- rainflow counting -----------------------------------------------------------------------

@dataclass(frozen=True)
class Cycles:
    """Rainflow cycles: a range, mean and count (1.0 or 0.5) each, in the load's unit."""

    ranges: np.ndarray
    means: np.ndarray
    counts: np.ndarray

    @property
    def total(self) -> float:
        return float(np.sum(self.counts))

    @property
    def max_range(self) -> float:
        return float(np.max(self.ranges)) if self.ranges.size else 0.0

    def damage_sum(self, exponent: float) -> float:
        """sum_i n_i S_i^m (unit^m)."""
        return float(np.sum(self.counts * self.ranges ** float(exponent)))


def rainflow_of_reversals(points) -> Cycles:
    """The ASTM E1049-85 (5.4.4) cycles of a sequence of turning points, by the `rainflow` library."""
    import rainflow
    rows = np.array([c[:3] for c in rainflow.extract_cycles(np.asarray(points, dtype=float).tolist())],
                    dtype=float).reshape(-1, 3)
    return Cycles(rows[:, 0].copy(), rows[:, 1].copy(), rows[:, 2].copy())


def rainflow_cycles(series, gate: float = DEFAULT_GATE) -> Cycles:
    """The rainflow cycles of a whole series (its turning points under `gate`, then counted)."""
    return rainflow_of_reversals(turning_points(series, gate))


def equivalent_cycles(duration: float, frequency: float = EQUIVALENT_FREQUENCY) -> float:
    """N_ref of the equivalent-frequency convention: frequency (Hz) x duration (s)."""
    return float(frequency) * float(duration)


def damage_equivalent_load(cycles: Cycles, exponent: float, n_ref: float) -> float:
    """(sum_i n_i S_i^m / N_ref)^(1/m), in the load's unit; 0 with no cycles, nan for N_ref <= 0."""
    m = float(exponent)
    if not n_ref > 0:
        return math.nan
    top = cycles.max_range
    if top == 0.0:
        return 0.0
    # scaled by the largest range: a torque of 1e7 N m to the 10th would near float64's limit
    return top * (float(np.sum(cycles.counts * (cycles.ranges / top) ** m)) / float(n_ref)) ** (1.0 / m)


def damage_equivalent_loads(cycles: Cycles, exponents=DEFAULT_EXPONENTS, n_ref: float = 1e7) -> dict:
    """{m: DEL(m)} at N_ref."""
    return {float(m): damage_equivalent_load(cycles, m, n_ref) for m in exponents}


def rescale_del(value: float, exponent: float, n_ref_from: float, n_ref_to: float) -> float:
    """The DEL at N_ref = n_ref_to of one given at n_ref_from: DEL (n_from / n_to)^(1/m)."""
    return float(value) * (float(n_ref_from) / float(n_ref_to)) ** (1.0 / float(exponent))


# --- turning points, streamed ----------------------------------------------------------------

# state: started, last kept reversal, candidate extreme, direction (+1, -1, 0), running min, max
@nb.njit(cache=True)
def _gated_reversals(x, gate, state, out):  # pragma: no cover - compiled
    started = state[0] != 0.0
    last, candidate, direction, low, high = state[1], state[2], state[3], state[4], state[5]
    n = 0
    for i in range(x.size):
        xi = x[i]
        if not np.isfinite(xi):
            continue
        if not started:
            started = True
            last = candidate = low = high = xi
            out[n] = xi
            n += 1
            continue
        if xi < low:
            low = xi
        if xi > high:
            high = xi
        h = gate * (high - low)
        if direction == 0.0:
            if abs(xi - last) > h:
                direction = 1.0 if xi > last else -1.0
                candidate = xi
        elif direction > 0.0:
            if xi > candidate:
                candidate = xi
            elif candidate - xi > h:
                out[n] = candidate
                n += 1
                last, candidate, direction = candidate, xi, -1.0
        else:
            if xi < candidate:
                candidate = xi
            elif xi - candidate > h:
                out[n] = candidate
                n += 1
                last, candidate, direction = candidate, xi, 1.0
    state[0] = 1.0 if started else 0.0
    state[1], state[2], state[3], state[4], state[5] = last, candidate, direction, low, high
    return n


class TurningPoints:
    """The turning points of a load fed in chunks (the module's gate); the last excursion's
    extreme stays pending until `points()`. Holds the turning points (float64) unless keep is
    False: then `add` hands the new ones on (to a StreamingRainflow) and keeps none."""

    def __init__(self, gate: float = DEFAULT_GATE, keep: bool = True):
        if not gate >= 0:
            raise ValueError(f"TurningPoints: the gate must be >= 0, got {gate!r}")
        self.gate, self.keep = float(gate), bool(keep)
        self._state = np.zeros(6)
        self._parts: list = []
        self.kept = 0  # turning points confirmed so far (the pending one aside)

    def add(self, samples) -> np.ndarray:
        """Feed samples; the turning points they confirmed."""
        x = np.ascontiguousarray(samples, dtype=np.float64).ravel()
        if x.size == 0:
            return np.zeros(0)
        out = np.empty(x.size)  # at most one turning point per sample
        n = _gated_reversals(x, self.gate, self._state, out)
        new = out[:n].copy()
        if n:
            if self.keep:
                self._parts.append(new)
            self.kept += n
        return new

    def pending(self) -> np.ndarray:
        """The last excursion's extreme, not confirmed yet (none before the load first moved)."""
        return np.array([self._state[2]]) if self._state[3] != 0.0 else np.zeros(0)

    def points(self) -> np.ndarray:
        if not self.keep:
            raise ValueError("TurningPoints(keep=False) hands its points on and keeps none")
        pending = [self.pending()] if self._state[3] != 0.0 else []
        return np.concatenate(self._parts + pending) if self._parts or pending else np.zeros(0)

    def cycles(self) -> Cycles:
        return rainflow_of_reversals(self.points())


def turning_points(series, gate: float = DEFAULT_GATE) -> np.ndarray:
    """The turning points of a whole series (as TurningPoints would give them)."""
    tp = TurningPoints(gate)
    tp.add(series)
    return tp.points()


# --- rainflow counting as the turning points come -----------------------------------------------

@nb.njit(cache=True)
def _rainflow_feed(points, stack, n, exponents, sums, tally):  # pragma: no cover - compiled
    """ASTM E1049-85 5.4.4 on turning points as they come: the residue lives in stack[:n] (its
    first point the starting point S); each closed range Y is counted at once (1 cycle, or 0.5
    when it contains S) into sums[k] += count Y^m_k and tally = [cycles, max range]. Returns the
    residue's new length (stack must hold n + points.size)."""
    for p in points:
        stack[n] = p
        n += 1
        while n >= 3:
            x = abs(stack[n - 1] - stack[n - 2])
            y = abs(stack[n - 2] - stack[n - 3])
            if x < y:
                break
            count = 0.5 if n == 3 else 1.0  # a range that contains S is a half cycle
            for k in range(exponents.size):
                sums[k] += count * y ** exponents[k]
            tally[0] += count
            if y > tally[1]:
                tally[1] = y
            if n == 3:
                stack[0] = stack[1]
                stack[1] = stack[2]
                n = 2
            else:
                stack[n - 3] = stack[n - 1]
                n -= 2
    return n


class StreamingRainflow:
    """Rainflow counting (ASTM E1049-85 5.4.4, as rainflow_of_reversals counts) of turning points fed
    in pieces: only the residue (the ranges not closed yet, a few dozen points) is held, and each
    closed cycle goes straight into the damage sums sum n S^m of the exponents; `finish()` counts
    the residue as half cycles. Memory does not grow with the run."""

    def __init__(self, exponents):
        self.exponents = np.asarray([float(m) for m in exponents], dtype=np.float64)
        self.sums = np.zeros(self.exponents.size)
        self.tally = np.zeros(2)  # cycles (half cycles 0.5), largest range
        self.stack = np.zeros(64)
        self.n = 0

    def add(self, points) -> None:
        points = np.ascontiguousarray(points, dtype=np.float64)
        if self.stack.size < self.n + points.size:
            grown = np.zeros(2 * (self.n + points.size))
            grown[:self.n] = self.stack[:self.n]
            self.stack = grown
        self.n = _rainflow_feed(points, self.stack, self.n, self.exponents, self.sums, self.tally)

    def finish(self) -> tuple:
        """(cycles, largest range, {m: sum n S^m}) with the residue's ranges as half cycles."""
        sums, tally = self.sums.copy(), self.tally.copy()
        residue = np.abs(np.diff(self.stack[:self.n]))
        for k, m in enumerate(self.exponents):
            sums[k] += 0.5 * float(np.sum(residue ** m))
        tally[0] += 0.5 * residue.size
        if residue.size:
            tally[1] = max(tally[1], float(residue.max()))
        return float(tally[0]), float(tally[1]), {float(m): float(s) for m, s in zip(self.exponents, sums)}


def damage_equivalent_load_of_sum(damage_sum: float, exponent: float, n_ref: float) -> float:
    """(sum n S^m / N_ref)^(1/m) from the damage sum itself; nan for N_ref <= 0."""
    if not n_ref > 0:
        return math.nan
    return (float(damage_sum) / float(n_ref)) ** (1.0 / float(exponent)) if damage_sum > 0 else 0.0


# --- load duration distribution ---------------------------------------------------------------

@dataclass(frozen=True)
class LoadDurationDistribution:
    """Time and revolutions at each torque level: bins [edges[i], edges[i+1])."""

    edges: np.ndarray  # N m
    time: np.ndarray  # s
    revolutions: np.ndarray  # 1
    bin_width: float  # N m
    unit: str = "N m"

    @property
    def levels(self) -> np.ndarray:
        """The bins' centres (N m)."""
        return 0.5 * (self.edges[:-1] + self.edges[1:])


def _bin_width(low: float, high: float, max_bins: int) -> float:
    """The smallest width 2^k whose bins, anchored at 0, cover [low, high] in at most max_bins."""
    scale = max(abs(low), abs(high))
    if scale == 0.0:
        return 1.0
    k = max(math.floor(math.log2(scale * FINEST_BIN)), -1000)
    if high > low:
        k = max(k, math.floor(math.log2((high - low) / max_bins)))
    width = 2.0 ** k
    while math.floor(high / width) - math.floor(low / width) + 1 > max_bins:
        width *= 2.0
    return width


class LoadDuration:
    """The load duration distribution of one torque, fed in chunks (the module's convention)."""

    def __init__(self, max_bins: int = DEFAULT_LDD_BINS):
        if int(max_bins) < 1:
            raise ValueError(f"LoadDuration: max_bins must be >= 1, got {max_bins!r}")
        self.max_bins = int(max_bins)
        self.width = None
        self.first = 0  # bin index of time[0]
        self.time = np.zeros(0)
        self.revolutions = np.zeros(0)
        self.low, self.high = math.inf, -math.inf
        self._previous = None  # the last finite sample: (t, torque, |omega|)

    def add(self, time, torque, speed) -> None:
        t = np.asarray(time, dtype=float).ravel()
        torque = np.asarray(torque, dtype=float).ravel()
        omega = np.abs(np.broadcast_to(np.asarray(speed, dtype=float), t.shape))
        finite = np.isfinite(t) & np.isfinite(torque) & np.isfinite(omega)
        t, torque, omega = t[finite], torque[finite], omega[finite]
        if self._previous is not None:
            p = self._previous
            t, torque, omega = np.r_[p[0], t], np.r_[p[1], torque], np.r_[p[2], omega]
        if t.size == 0:
            return
        self._previous = (t[-1], torque[-1], omega[-1])
        if t.size < 2:
            return
        dt = np.diff(t)
        level = 0.5 * (torque[1:] + torque[:-1])
        revolutions = 0.5 * (omega[1:] + omega[:-1]) * dt / (2.0 * math.pi)
        self.low, self.high = min(self.low, float(level.min())), max(self.high, float(level.max()))
        width = _bin_width(self.low, self.high, self.max_bins)
        if self.width is None:
            self.width = width
        elif width > self.width:
            self._merge(width)
        index = np.floor(level / self.width).astype(np.int64)
        lo = int(index.min()) if self.time.size == 0 else min(self.first, int(index.min()))
        hi = int(index.max()) if self.time.size == 0 else max(self.first + self.time.size - 1, int(index.max()))
        size = hi - lo + 1
        self.time = self._placed(self.time, lo, size) + np.bincount(index - lo, weights=dt, minlength=size)
        self.revolutions = (self._placed(self.revolutions, lo, size)
                            + np.bincount(index - lo, weights=revolutions, minlength=size))
        self.first = lo

    def _placed(self, values, lo: int, size: int) -> np.ndarray:
        out = np.zeros(size)
        out[self.first - lo:self.first - lo + values.size] = values
        return out

    def _merge(self, width: float) -> None:
        """Widen the bins to `width` (a power of two times the current width): pairs merge exactly."""
        factor = int(round(width / self.width))
        if self.time.size:
            index = np.arange(self.first, self.first + self.time.size) // factor
            first = int(index[0])
            self.time = np.bincount(index - first, weights=self.time)
            self.revolutions = np.bincount(index - first, weights=self.revolutions)
            self.first = first
        self.width = width

    def result(self) -> LoadDurationDistribution:
        width = self.width if self.width is not None else 1.0
        edges = (self.first + np.arange(self.time.size + 1)) * width if self.time.size else np.zeros(0)
        return LoadDurationDistribution(edges, self.time.copy(), self.revolutions.copy(), float(width))


def load_duration(time, torque, speed, max_bins: int = DEFAULT_LDD_BINS) -> LoadDurationDistribution:
    """The load duration distribution of a whole torque series (speed rad/s: an array or a number)."""
    acc = LoadDuration(max_bins)
    acc.add(time, torque, speed)
    return acc.result()


# --- the sink and its result -----------------------------------------------------------------

@dataclass(frozen=True)
class ChannelFatigue:
    name: str
    kind: str
    unit: str
    damage_equivalent_loads: dict  # {m: DEL at n_ref}, in `unit`
    n_ref: float
    cycles: float  # the rainflow count, half cycles 0.5
    turning_points: int
    max_range: float  # in `unit`
    load_duration: LoadDurationDistribution | None = None  # shaft torques
    rainflow: Cycles | None = None  # the cycles themselves, when asked for

    def damage_equivalent_load(self, exponent: float, n_ref: float | None = None) -> float:
        """DEL(m) at `n_ref` (None: this result's N_ref)."""
        value = self.damage_equivalent_loads[float(exponent)]
        return value if n_ref is None else rescale_del(value, exponent, self.n_ref, n_ref)


@dataclass(frozen=True)
class FatigueResult:
    t_from: float  # s: the window asked for starts here
    t_start: float  # s: its first sample (nan with none)
    t_end: float  # s: its last sample
    samples: int
    exponents: tuple
    n_ref: float
    n_ref_rule: str  # how N_ref was chosen
    gate: float
    status: str
    channels: dict = field(default_factory=dict)  # name -> ChannelFatigue

    @property
    def duration(self) -> float:
        return self.t_end - self.t_start if self.samples else 0.0

    def to_dict(self) -> dict:
        """Plain lists, dicts, strings and numbers (json.dumps-able)."""
        def channel(c: ChannelFatigue) -> dict:
            d = {"name": c.name, "kind": c.kind, "unit": c.unit, "n_ref": c.n_ref, "cycles": c.cycles,
                 "turning_points": c.turning_points, "max_range": c.max_range,
                 "damage_equivalent_loads": {str(m): v for m, v in c.damage_equivalent_loads.items()}}
            if c.load_duration is not None:
                ldd = asdict(c.load_duration)
                d["load_duration"] = {k: v.tolist() if isinstance(v, np.ndarray) else v for k, v in ldd.items()}
            return d
        return {"t_from": self.t_from, "t_start": self.t_start, "t_end": self.t_end, "duration": self.duration,
                "samples": self.samples, "exponents": list(self.exponents), "n_ref": self.n_ref,
                "n_ref_rule": self.n_ref_rule, "gate": self.gate, "status": self.status,
                "channels": {name: channel(c) for name, c in self.channels.items()}}


class FatigueSink(Sink):
    """A run's fatigue over the analysed window (t >= t_from), chunk by chunk: the turning points of
    every load of `load_channels` that the `channels` patterns select (gearnet.output.channels.select;
    None: all), counted as they come (StreamingRainflow; keep_cycles: kept, and counted by the
    library at close), and the LDD of the shaft torques. close() returns a FatigueResult.
    A pattern that matches none of the loads is a KeyError at the first chunk."""

    def __init__(self, t_from: float, channels=None, exponents=DEFAULT_EXPONENTS, n_ref: float | None = None,
                 gate: float = DEFAULT_GATE, ldd_bins: int = DEFAULT_LDD_BINS, keep_cycles: bool = False):
        self.path, self.t_from = None, float(t_from)
        self.patterns = None if channels is None else list([channels] if isinstance(channels, str) else channels)
        self.exponents = tuple(float(m) for m in exponents)
        lo, hi = WOEHLER_RANGE
        if not self.exponents or any(not lo <= m <= hi for m in self.exponents):
            raise ValueError(f"FatigueSink: Woehler exponents must be from {lo:g} to {hi:g}, got {exponents!r}")
        if n_ref is not None and not n_ref > 0:
            raise ValueError(f"FatigueSink: n_ref must be > 0 (or None for 1 Hz x duration), got {n_ref!r}")
        self.n_ref, self.gate, self.ldd_bins, self.keep_cycles = n_ref, float(gate), int(ldd_bins), keep_cycles
        self.info = None
        self._reset()

    def _reset(self) -> None:
        self.loads, self.points, self.durations, self.counters = None, {}, {}, {}
        self.samples, self.t_start, self.t_end = 0, math.nan, math.nan

    def open(self, info, meta: dict) -> None:
        self.info = info
        self._reset()

    def write(self, chunk) -> None:
        if self.loads is None:
            loads = load_channels(chunk, self.info)
            chosen = set(select([c.name for c in loads], self.patterns)) if self.patterns is not None else None
            self.loads = [c for c in loads if chosen is None or c.name in chosen]
            self.points = {c.name: TurningPoints(self.gate, keep=self.keep_cycles) for c in self.loads}
            self.counters = {} if self.keep_cycles else {c.name: StreamingRainflow(self.exponents) for c in self.loads}
            self.durations = {c.name: LoadDuration(self.ldd_bins) for c in self.loads if c.load_duration}
        time = np.asarray(chunk.time, dtype=float)
        keep = time >= self.t_from - 1e-12
        if not keep.any():
            return
        t = time[keep]
        if self.samples == 0:
            self.t_start = float(t[0])
        self.t_end = float(t[-1])
        self.samples += int(t.size)
        for c in self.loads:
            values = c.samples(chunk)[keep]
            new = self.points[c.name].add(values)
            if c.name in self.counters:
                self.counters[c.name].add(new)
            if c.name in self.durations:
                speed = c.speed(chunk)
                self.durations[c.name].add(t, values, speed[keep] if np.ndim(speed) else speed)

    def close(self, status: str) -> FatigueResult:
        duration = self.t_end - self.t_start if self.samples else 0.0
        if self.n_ref is None:
            n_ref = equivalent_cycles(duration)
            rule = f"{EQUIVALENT_FREQUENCY:g} Hz equivalent: N_ref = {EQUIVALENT_FREQUENCY:g} Hz x {duration:g} s"
        else:
            n_ref, rule = float(self.n_ref), f"given: N_ref = {float(self.n_ref):g} cycles"
        channels = {}
        for c in self.loads or []:
            tp = self.points[c.name]
            ldd = self.durations[c.name].result() if c.name in self.durations else None
            if self.keep_cycles:  # the cycles themselves: the turning points kept, counted by the library
                points = tp.points()
                cycles = rainflow_of_reversals(points)
                channels[c.name] = ChannelFatigue(
                    c.name, c.kind, c.unit, damage_equivalent_loads(cycles, self.exponents, n_ref), n_ref,
                    cycles.total, int(points.size), cycles.max_range, ldd, cycles)
                continue
            counter = self.counters[c.name]
            pending = tp.pending()
            counter.add(pending)
            count, top, sums = counter.finish()
            dels = {m: damage_equivalent_load_of_sum(sums[m], m, n_ref) for m in self.exponents}
            channels[c.name] = ChannelFatigue(c.name, c.kind, c.unit, dels, n_ref, count, tp.kept + pending.size,
                                              top, ldd, None)
        return FatigueResult(self.t_from, self.t_start, self.t_end, self.samples, self.exponents, n_ref, rule,
                             self.gate, status, channels)

    def abort(self) -> None:
        self._reset()


def fatigue_of(results, t_from: float | None = None, **options) -> FatigueResult:
    """FatigueSink over whole Results. t_from None: the analysed window (gearnet.analysis.window:
    the run's spectrum_skip, else the first 10 %). `options`: FatigueSink's."""
    if t_from is None:
        from .window import first_sample, startup_skip
        t = np.asarray(results.time, dtype=float)
        run = results.info.run if results.info is not None else {}
        skip, _ = startup_skip(run.get("spectrum_skip"), t[0], t[-1]) if t.size else (0.0, "")
        t_from = float(t[first_sample(t, skip)]) if t.size else 0.0
    sink = FatigueSink(t_from, **options)
    sink.open(results.info, results.meta)
    sink.write(results)
    return sink.close(results.status)
