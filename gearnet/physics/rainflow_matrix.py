"""The range-mean (Markov) matrix of rainflow cycles, built as they are counted, with the damage of each
cell kept exactly so that the DEL is recomputed from the matrix alone.

    MarkovMatrix(exponents, bins=MARKOV_BINS)
        .add(ranges, means, counts)        # cycles in any number of pieces
        .cells() -> (index (k, 2) int: range bin, mean bin; cycles (k,); sums (k, exponents))
        .bin_width, .to_dict(), MarkovMatrix.from_dict(d), .coarsened(width)
        .rows() -> [{range_lo, range_hi, mean_lo, mean_hi, cycles, range_eq_m3, ...}]
    combined(matrices, weights) -> MarkovMatrix             # sum_c w_c M_c at a common width
        .damage_equivalent_load(m, n_ref)  # from the cells: (sum_cells n S_eq^m / N_ref)^(1/m)

Conventions:

- Bins: square cells of one width w = 2^k (a power of two, anchored at 0) on both axes, the
  range's bin i covering [i w, (i + 1) w) and the mean's bin j covering [j w, (j + 1) w) (j < 0
  for a negative mean), in the load's SI unit. w is the smallest power of two with which the
  ranges and the means each span at most `bins` bins (default 32), so that the matrix of a
  streamed count widens its cells as the load's extremes grow (a cell of width w lies in one
  cell of width 2w: cells merge exactly), and the matrices of several cases combine at the
  coarsest width (gearnet.design.lifetime), as the load duration distributions do.
- Each cell keeps its cycles (half cycles 0.5) and its damage sums sum n S^m for the exponents
  (exact, the S of each cycle itself); its damage-equivalent range S_eq(m) = (sum n S^m /
  sum n)^(1/m) lies within the cell's range bin, and sum_cells n S_eq^m = sum_cycles n S^m:
  the DEL from the matrix is the DEL of the cycles (round-off), and a tool that reads only the
  bins bounds it between their lower and upper edges.
"""
from __future__ import annotations

import math

import numpy as np

_SHIFT = 2 ** 32
SIGNIFICANT = 12  # digits of a cell's numbers in to_dict
MARKOV_BINS = 32  # per axis, at most (16 to 32 used: a power of two wide); at most bins^2 cells a load


class MarkovMatrix:
    """Rainflow cycles binned by range and mean (module docstring)."""

    def __init__(self, exponents, bins: int = MARKOV_BINS):
        self.exponents = tuple(float(m) for m in exponents)
        self.bins = int(bins)
        self.bin_width = 0.0  # no cycle yet
        self._index = np.zeros((0, 2), dtype=np.int64)
        self._values = np.zeros((0, 1 + len(self.exponents)))  # cycles, then sum n S^m per exponent

    def add(self, ranges, means, counts) -> None:
        ranges, means = np.asarray(ranges, float).ravel(), np.asarray(means, float).ravel()
        counts = np.broadcast_to(np.asarray(counts, float), ranges.shape)
        if not ranges.size:
            return
        width = self.bin_width or _width(float(ranges.max()), float(means.max() - means.min()), self.bins)
        while True:
            index = np.column_stack([np.floor(ranges / width), np.floor(means / width)]).astype(np.int64)
            both = np.concatenate([self._coarse(width), index])
            if both[:, 0].max() < self.bins and both[:, 1].max() - both[:, 1].min() < self.bins:
                break
            width *= 2.0
        values = np.column_stack([counts] + [counts * ranges ** m for m in self.exponents])
        self._index, self._values = _summed(both, np.concatenate([self._values, values]))
        self.bin_width = width

    def _coarse(self, width: float) -> np.ndarray:
        """The cells' indices at a width a power of two above the current one."""
        if not self._index.size:
            return self._index
        factor = int(round(width / self.bin_width))
        return self._index // factor

    def coarsened(self, width: float) -> MarkovMatrix:
        """This matrix at a coarser bin width (a power of two times its own)."""
        out = MarkovMatrix(self.exponents, self.bins)
        out._index, out._values = _summed(self._coarse(width), self._values.copy())
        out.bin_width = float(width)
        return out

    def cells(self) -> tuple:
        return self._index.copy(), self._values[:, 0].copy(), self._values[:, 1:].copy()

    @property
    def cycles(self) -> float:
        return float(self._values[:, 0].sum())

    def damage_sum(self, exponent: float) -> float:
        return float(self._values[:, 1 + self.exponents.index(float(exponent))].sum())

    def damage_equivalent_load(self, exponent: float, n_ref: float) -> float:
        """(sum_cells n S_eq^m / N_ref)^(1/m) (= the cycles' DEL); 0 without cycles, nan for N_ref <= 0."""
        if not n_ref > 0:
            return math.nan
        total = self.damage_sum(exponent)
        return (total / float(n_ref)) ** (1.0 / float(exponent)) if total > 0 else 0.0

    def rows(self) -> list:
        """A dict per cell, by range bin then mean bin: its bins' edges, its cycles, its S_eq(m)."""
        w, out = self.bin_width, []
        for (i, j), v in sorted(zip(map(tuple, self._index.tolist()), self._values), key=lambda r: r[0]):
            row = {"range_lo": i * w, "range_hi": (i + 1) * w, "mean_lo": j * w, "mean_hi": (j + 1) * w,
                   "cycles": float(v[0])}
            for k, m in enumerate(self.exponents):
                row[f"range_eq_m{m:g}"] = float((v[1 + k] / v[0]) ** (1.0 / m)) if v[0] > 0 else 0.0
            out.append(row)
        return out

    def to_dict(self) -> dict:
        """Plain lists (json.dumps-able): bin_width, exponents, cells [[i, j, cycles, sums...]], the numbers
        to SIGNIFICANT digits (a sweep row's size; the DEL from them within 1e-11)."""
        digits = f"{{:.{SIGNIFICANT}g}}".format  # on Python floats (tolist): 3.5 times numpy scalars' speed
        return {"bin_width": self.bin_width, "bins": self.bins, "exponents": list(self.exponents),
                "cells": [[i, j, *map(float, map(digits, v))]
                          for (i, j), v in zip(self._index.tolist(), self._values.tolist())]}

    @classmethod
    def from_dict(cls, d: dict) -> MarkovMatrix:
        out = cls(d["exponents"], d.get("bins", MARKOV_BINS))
        cells = np.asarray(d["cells"], float).reshape(-1, 3 + len(out.exponents))
        out._index = cells[:, :2].astype(np.int64)
        out._values = cells[:, 2:].copy()
        out.bin_width = float(d["bin_width"])
        return out


def combined(matrices, weights, bins: int = MARKOV_BINS) -> MarkovMatrix:
    """sum_c weight_c x matrix_c (their cycles and damage sums), at the coarsest of their widths or a
    power of two above it, so that the sum spans at most `bins` bins per axis (gearnet.design.lifetime)."""
    matrices = [m for m in matrices]
    out = MarkovMatrix(matrices[0].exponents if matrices else (), bins)
    used = [(m, float(w)) for m, w in zip(matrices, weights) if m.bin_width > 0 and m._index.size]
    if not used:
        return out
    width = max(m.bin_width for m, _ in used)
    while True:
        index = np.concatenate([m._coarse(width) for m, _ in used])
        if index[:, 0].max() < bins and index[:, 1].max() - index[:, 1].min() < bins:
            break
        width *= 2.0
    out._index, out._values = _summed(index, np.concatenate([w * m._values for m, w in used]))
    out.bin_width = width
    return out


def _width(range_span: float, mean_span: float, bins: int) -> float:
    span = max(range_span, mean_span)
    if not span > 0:
        return 1.0 if span == 0 else math.nan
    return 2.0 ** math.ceil(math.log2(span / bins))


def _summed(index: np.ndarray, values: np.ndarray) -> tuple:
    """Rows of equal index added: (unique index, summed values)."""
    if not index.size:
        return index.reshape(0, 2), values.reshape(0, values.shape[1])
    # one int64 key per cell (range bin < 2^31, mean bin within +-2^31): a 1-D unique, fast
    keys, inverse = np.unique(index[:, 0] * _SHIFT + index[:, 1], return_inverse=True)
    out = np.zeros((len(keys), values.shape[1]))
    np.add.at(out, inverse.ravel(), values)
    rows = np.column_stack([np.floor_divide(keys + _SHIFT // 2, _SHIFT), (keys + _SHIFT // 2) % _SHIFT - _SHIFT // 2])
    return rows.astype(np.int64), out
