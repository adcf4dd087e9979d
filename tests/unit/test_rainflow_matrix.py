"""The range-mean (Markov) matrix of rainflow cycles (gearnet.physics.rainflow_matrix) and the residue
conventions of the rainflow count (gearnet.physics.rainflow, residue="half" | "repeated"): hand
calculations, and the matrix of a streamed count against the cycles themselves."""
from __future__ import annotations

import json

import numpy as np
import pytest

from gearnet.physics.rainflow import (
    StreamingRainflow,
    TurningPoints,
    damage_equivalent_load,
    rainflow_cycles,
    rainflow_of_reversals,
)
from gearnet.physics.rainflow_matrix import MarkovMatrix, combined

ROUND_OFF = 1e-12  # relative: sums of a few thousand products


def test_cells_of_three_cycles_by_hand():
    """Ranges 1, 3, 3 N at means 0.5, -1, 10 N (counts 1, 0.5, 1): the spans are 3 N (range) and 11 N
    (mean), so with 4 bins per axis the width is 4 N (11 / 4 = 2.75 -> 4: a power of two). Cells (range
    bin, mean bin): (0, 0) the 1 N cycle, (0, -1) the half 3 N cycle (mean -1 N), (0, 2) the 3 N at 10 N;
    damage sums n S^3: 1, 13.5, 27 N^3."""
    m = MarkovMatrix([3.0], bins=4)
    m.add([1.0, 3.0, 3.0], [0.5, -1.0, 10.0], [1.0, 0.5, 1.0])
    assert m.bin_width == 4.0
    index, cycles, sums = m.cells()
    assert sorted(map(tuple, index.tolist())) == [(0, -1), (0, 0), (0, 2)]
    by_cell = {tuple(i): (c, s[0]) for i, c, s in zip(index.tolist(), cycles, sums)}
    assert by_cell[(0, 0)] == (1.0, 1.0) and by_cell[(0, -1)] == (0.5, 13.5) and by_cell[(0, 2)] == (1.0, 27.0)
    rows = m.rows()
    assert rows[0]["mean_lo"] == -4.0 and rows[0]["mean_hi"] == 0.0 and rows[0]["range_eq_m3"] == pytest.approx(3.0)
    # the DEL from the matrix: (1 + 13.5 + 27) / N_ref, N_ref = 2: (41.5 / 2)^(1/3)
    assert m.damage_equivalent_load(3.0, 2.0) == pytest.approx((41.5 / 2) ** (1 / 3), rel=ROUND_OFF)


def test_streamed_matrix_is_the_matrix_of_the_cycles():
    """A random walk fed in 13 chunks: the streamed matrix (StreamingRainflow(matrix=True)) has the cells,
    cycles and damage sums of the library's cycles of the whole series binned at once (ROUND_OFF), each
    cell's damage-equivalent range inside its range bin, and its DEL the cycles' DEL."""
    rng = np.random.default_rng(0)
    y = np.cumsum(rng.normal(size=20_000)) * 1e3 + 5e5
    tp, counter = TurningPoints(), StreamingRainflow([3, 5, 8, 10], matrix=True)
    for chunk in np.array_split(y, 13):
        counter.add(tp.add(chunk))
    counter.add(tp.pending())
    count, _, sums = counter.finish()
    cycles = rainflow_cycles(y)
    whole = MarkovMatrix([3, 5, 8, 10])
    whole.add(cycles.ranges, cycles.means, cycles.counts)
    streamed = counter.matrix
    assert streamed.bin_width == whole.bin_width
    np.testing.assert_array_equal(streamed.cells()[0], whole.cells()[0])
    np.testing.assert_allclose(streamed.cells()[1], whole.cells()[1], rtol=ROUND_OFF)
    np.testing.assert_allclose(streamed.cells()[2], whole.cells()[2], rtol=ROUND_OFF)
    assert streamed.cycles == count == cycles.total
    for m in (3, 5, 8, 10):
        assert streamed.damage_sum(m) == pytest.approx(sums[float(m)], rel=ROUND_OFF)
        assert streamed.damage_equivalent_load(m, 600.0) == pytest.approx(
            damage_equivalent_load(cycles, m, 600.0), rel=ROUND_OFF)
    for row in streamed.rows():
        for m in (3, 5, 8, 10):
            assert row["range_lo"] <= row[f"range_eq_m{m}"] <= row["range_hi"]
    spans = np.array([[r["range_hi"], r["mean_lo"], r["mean_hi"]] for r in streamed.rows()]) / streamed.bin_width
    assert spans[:, 0].max() <= 32 and spans[:, 2].max() - spans[:, 1].min() <= 32


def test_coarsening_and_combining_keep_the_damage():
    """A cell of width w lies in one of width 2w: coarsening keeps every cycle and damage sum; the
    weighted sum of two matrices of different widths has w_a D_a + w_b D_b (ROUND_OFF); a round trip
    through JSON (the sweep table's column) changes nothing."""
    rng = np.random.default_rng(1)
    a, b = MarkovMatrix([3, 10]), MarkovMatrix([3, 10])
    a.add(rng.uniform(0, 100, 500), rng.uniform(-50, 50, 500), 1.0)
    b.add(rng.uniform(0, 1000, 500), rng.uniform(500, 900, 500), 0.5)
    coarse = a.coarsened(4 * a.bin_width)
    assert coarse.cycles == a.cycles and coarse.damage_sum(10) == pytest.approx(a.damage_sum(10), rel=ROUND_OFF)
    both = combined([a, b], [2.0, 3.0])
    assert both.bin_width >= b.bin_width
    assert both.cycles == pytest.approx(2 * 500 + 3 * 250, rel=ROUND_OFF)
    assert both.damage_sum(3) == pytest.approx(2 * a.damage_sum(3) + 3 * b.damage_sum(3), rel=ROUND_OFF)
    again = MarkovMatrix.from_dict(json.loads(json.dumps(both.to_dict())))  # 12 significant digits
    assert again.cycles == pytest.approx(both.cycles, rel=1e-11)
    for m in (3, 10):
        assert again.damage_sum(m) == pytest.approx(both.damage_sum(m), rel=1e-11)


def test_to_dict_cells_are_each_number_to_twelve_significant_digits():
    """A cell [i, j, cycles, sums...]: the bin indices as ints and each number as f"{x:.12g}" read back,
    the same text in JSON as the numbers rounded one by one."""
    rng = np.random.default_rng(3)
    m = MarkovMatrix([3, 4, 10])
    m.add(rng.uniform(0, 1e5, 2000), rng.uniform(-3e4, 2e4, 2000), rng.choice([0.5, 1.0], 2000))
    index, cycles, sums = m.cells()
    expected = [[int(i), int(j), *(float(f"{x:.12g}") for x in [c, *s])]
                for (i, j), c, s in zip(index, cycles, sums)]
    cells = m.to_dict()["cells"]
    assert len(cells) > 100 and all(type(i) is int and type(j) is int for i, j, *_ in cells)
    assert json.dumps(cells) == json.dumps(expected)


def test_repeated_residue_by_hand():
    """Turning points 0, 4, 1, 3, 0 (N): the four-point method closes 1-3 (2 N), its residue 0, 4, 0
    closes by repetition into one full 4 N cycle: repeated = {2 N: 1, 4 N: 1}; ASTM counts 1-3 as a
    full cycle and 0-4, 4-0 as halves: the same damage, 2^3 + 4^3 = 72 N^3."""
    repeated = rainflow_of_reversals([0.0, 4.0, 1.0, 3.0, 0.0], residue="repeated")
    assert sorted(zip(repeated.ranges.tolist(), repeated.counts.tolist())) == [(2.0, 1.0), (4.0, 1.0)]
    half = rainflow_of_reversals([0.0, 4.0, 1.0, 3.0, 0.0])
    assert half.damage_sum(3) == repeated.damage_sum(3) == 8.0 + 64.0
    # an open end: 0, 4, 1 leaves 4 and 3 N as halves (ASTM: 3.5 N at m = 1). Repeated, fatpack's joint
    # (concatenate_reversals, as pCrunch counts) keeps the 1 before the next 0 and drops the 0: 0, 4, 1, 4,
    # 1 closes one 3 N cycle (a series repeated sample by sample would close 4 N: the joint's 1 N is lost)
    assert rainflow_of_reversals([0.0, 4.0, 1.0]).damage_sum(1) == pytest.approx(3.5)
    assert rainflow_of_reversals([0.0, 4.0, 1.0], residue="repeated").damage_sum(1) == pytest.approx(3.0)
    with pytest.raises(ValueError, match="residue is one of half, repeated"):
        rainflow_of_reversals([0.0, 1.0], residue="full")


@pytest.mark.parametrize("cell, fragment", [
    ("not json", "not JSON"),
    (json.dumps({"bin_width": 3.0, "bins": 32, "exponents": [3.0], "cells": []}), "power of two"),
    (json.dumps({"bin_width": 4.0, "bins": 32, "exponents": [50.0], "cells": []}), "exponents must be"),
    (json.dumps({"bin_width": 4.0, "bins": 32, "exponents": [3.0], "cells": [[32, 0, 1.0, 1.0]]}), "range bin"),
    (json.dumps({"bin_width": 4.0, "bins": 32, "exponents": [3.0], "cells": [[1, 0, -1.0, 1.0]]}), ">= 0"),
    (json.dumps({"bin_width": 4.0, "bins": 32, "exponents": [3.0], "cells": [[1, 0, 1.0]]}), "a cell"),
    (json.dumps({"bin_width": 4.0}), "expected {bin_width, bins, exponents, cells}"),
])
def test_a_bad_matrix_in_a_sweep_row_is_one_located_line(cell, fragment):
    """gearnet life reads each case's matrix from its row: a bad one is a LifeTableError naming the row,
    the column and what is wrong, on one line."""
    import pandas as pd

    from gearnet.design.life_table import LifeTableError, rainflow_matrix
    df = pd.DataFrame({"case": ["c1"], "main_shaft.T.rainflow": [cell]})
    with pytest.raises(LifeTableError) as err:
        rainflow_matrix(df, 0, "main_shaft.T.rainflow")
    text = str(err.value)
    assert "row 1 (case c1), column 'main_shaft.T.rainflow'" in text and fragment in text and "\n" not in text
    good = json.dumps({"bin_width": 4.0, "bins": 32, "exponents": [3.0], "cells": [[1, -2, 2.0, 250.0]]})
    matrix = rainflow_matrix(pd.DataFrame({"case": ["c1"], "m.rainflow": [good]}), 0, "m.rainflow")
    assert matrix.rows()[0]["mean_lo"] == -8.0 and matrix.rows()[0]["range_eq_m3"] == pytest.approx(5.0)
