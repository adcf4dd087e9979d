"""A run starts from a state that does not ring: the bundled gearbox in a steady wind, from its
default initial state (the static equilibrium of the loads at t = 0), keeps its first torsional
mode (2.35 Hz, zeta 0.05 %) quiet. The oscillation of the turbulent default run is forced by the
wind (docs/model.md section 9.4), not a start-up transient."""
from __future__ import annotations

import numpy as np
import scipy.signal
from conftest import read_yaml

import gearnet
from gearnet.assembly.bundled import ASSEMBLY_DIR, LIBRARY_DIR


def test_steady_wind_run_does_not_ring():
    doc = read_yaml(ASSEMBLY_DIR / "ren2015_wind_turbine.yaml")
    doc["library"] = [str(LIBRARY_DIR)]
    doc["loads"]["rotor_torque"]["wind"]["intensity"] = 1e-6  # a steady wind
    model = gearnet.load(doc)
    res = model.simulate(1.0, dt=1e-5, method="rk4", output_dt=1e-3)
    torque = res.support_force["main_shaft"][:, 0]
    sos = scipy.signal.butter(4, [1.5, 4.0], "bandpass", fs=1e3, output="sos")
    band = np.abs(scipy.signal.sosfiltfilt(sos, torque)).max()
    # Measured: 6 kN m on a mean of 1.1 MN m (0.5 %); a start-up transient of the lightly damped
    # mode would stay at its initial size for the whole run (decay time 1 / (zeta omega) ~ 130 s).
    assert band < 0.01 * abs(torque.mean())
