# The Ren et al. (2015) gearbox as a variable-speed 2 MW turbine in power production, an IEC
# 61400-1 DLC 1.2-style fatigue set: normal turbulence (class B) at mean winds from cut-in to
# cut-out in 2 m/s bins (4, 6, ..., 24 m/s: cut-in 3.5 m/s, cut-out 25 m/s on the operating curve
# of assemblies/ren2015_wind_turbine_operating.yaml), six turbulence seeds each, 630 s per case,
# the first 30 s left out as start-up: 66 cases, about 16 core-hours at the real-time factor of
# 0.74 measured for 600 s runs (README, "Long runs"). Each case's analysed 600 s has its bin's mean
# wind exactly and the class's sigma_1 (the Kaimal synthesis rescaled as TurbSim does, docs/model.md
# section 11.1): the wind's window is the analysis window.
#
#   gearnet sweep ren2015_dlc12                       # -> ren2015_dlc12.parquet (a Dask cluster)
#   gearnet life ren2015_dlc12.parquet --class II     # lifetime DELs, load durations, bearing L10
#
# Every case runs at its own operating point (the rotor speed and mean torques follow the curve)
# with its wind series as long as the run. The table holds, per case, the statistics of the
# channels below and the design loads (damage-equivalent loads of the mesh forces, shaft torques
# and bearing radial loads; load durations of the shaft torques; bearing lives) over 30 - 630 s.
# Samples every 0.5 ms: the high-speed mesh at 697.5 Hz is resolved, its harmonics are not (the
# rainflow count of a mesh force then sees its cycles, not the shape of each tooth pass).
name: ren2015_dlc12
description: Ren et al. (2015) gearbox on its operating curve, DLC 1.2-style, 4 - 24 m/s in 2 m/s bins, six seeds, 600 s analysed
base: ../assemblies/ren2015_wind_turbine_operating.yaml
set:
  loads.rotor_torque.wind.duration: 630 s
  loads.rotor_torque.wind.window_start: 30 s     # = analysis.skip
  loads.rotor_torque.wind.window_end: 630 s      # = run.t_end
grid:
  loads.rotor_torque.wind.mean: [4 m/s, 6 m/s, 8 m/s, 10 m/s, 12 m/s, 14 m/s, 16 m/s, 18 m/s, 20 m/s, 22 m/s, 24 m/s]
  loads.rotor_torque.wind.seed: [1, 2, 3, 4, 5, 6]
run: {t_end: 630 s, dt: 1e-5 s, output_dt: 5e-4 s, method: rk4}
outputs:
  store: false
  channels: ["*.theta", "*.force", "*.F[xyz]", "*.T", "loads.*", "wind.speed"]
analysis:
  skip: 30 s
