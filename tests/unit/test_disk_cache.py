"""The derived-data cache (gearnet.disk_cache, issue 18, start-up): a result read back from disk is
the computed one bit for bit, an argument, a module source or a library version of its own gets
an entry of its own, and a cache that is off, unwritable or damaged costs only the computation."""
from __future__ import annotations

import numpy as np
import pytest

from gearnet import disk_cache
from gearnet.disk_cache import on_disk
from gearnet.physics import rolling_contact, wind

CALLS = []


@on_disk
def _slow(x, n):
    CALLS.append((x, n))
    return np.linspace(0.0, x, n), x / 3.0


@pytest.fixture
def cache(monkeypatch, tmp_path):
    monkeypatch.setenv(disk_cache.ENV, str(tmp_path / "cache"))
    CALLS.clear()
    return tmp_path / "cache"


def test_a_result_is_computed_once_and_read_back_bit_for_bit(cache):
    first = _slow(0.1, 5)
    second = _slow(0.1, 5)
    assert CALLS == [(0.1, 5)]
    assert np.array_equal(first[0], second[0]) and first[1] == second[1] and type(second[1]) is float
    assert not second[0].flags.writeable  # shared, as through functools.lru_cache
    _slow(np.float64(0.1), 5)  # the same value: one key
    _slow(np.nextafter(0.1, 1.0), 5)  # the next float: an entry of its own
    assert CALLS == [(0.1, 5), (np.nextafter(0.1, 1.0), 5)]
    assert len(list(cache.glob("slow-*.npz"))) == 2


def test_a_damaged_entry_is_computed_again(cache):
    _slow(2.0, 3)
    (entry,) = cache.glob("slow-*.npz")
    entry.write_bytes(b"not an npz")
    again = _slow(2.0, 3)
    assert len(CALLS) == 2 and again[1] == 2.0 / 3.0
    assert _slow(2.0, 3)[1] == 2.0 / 3.0 and len(CALLS) == 2  # rewritten whole


def test_off_or_unwritable_only_computes(monkeypatch, tmp_path):
    CALLS.clear()
    monkeypatch.setenv(disk_cache.ENV, "off")
    _slow(1.0, 2)
    _slow(1.0, 2)
    assert len(CALLS) == 2
    blocker = tmp_path / "file"
    blocker.write_text("x")
    monkeypatch.setenv(disk_cache.ENV, str(blocker / "cache"))  # a folder under a file cannot be made
    assert _slow(1.0, 2)[1] == 1.0 / 3.0 and len(CALLS) == 3


def test_the_key_holds_the_module_source_and_the_library_versions(cache, monkeypatch):
    path = disk_cache.entry_path(_slow, (1.0, 2))
    monkeypatch.setattr(disk_cache, "_source_digest", lambda module: "another source or scipy")
    assert disk_cache.entry_path(_slow, (1.0, 2)) != path
    monkeypatch.setenv(disk_cache.ENV, "off")
    assert disk_cache.entry_path(_slow, (1.0, 2)) is None


def test_the_default_folder_follows_xdg(monkeypatch, tmp_path):
    monkeypatch.delenv(disk_cache.ENV)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert disk_cache.cache_folder() == tmp_path / "gearnet"


def test_the_ar_fit_and_the_hertz_constants_from_disk_equal_their_computation(cache):
    scale = 340.2 / 11.0
    computed = wind._fit_unit.uncached(0.1, None, scale)
    wind._fit_unit(0.1, None, scale)  # stored
    read = wind._fit_unit(0.1, None, scale)
    assert read[0].size == computed[0].size == 384  # the order of the module docstring's example
    assert all(np.array_equal(a, b) for a, b in zip(read, computed))
    args = (1.0 / 0.01, 0.9, rolling_contact.E_STEEL, rolling_contact.NU_STEEL,
            rolling_contact.E_STEEL, rolling_contact.NU_STEEL)
    direct = rolling_contact._point_contact_numbers.uncached(*args)
    rolling_contact._point_contact_numbers(*args)
    assert rolling_contact._point_contact_numbers(*args) == direct
