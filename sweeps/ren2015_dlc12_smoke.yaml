# A small variant of sweeps/ren2015_dlc12.yaml that the tests run end to end (sweep, then
# `gearnet life`): three mean winds (below, near and above rated), two seeds each, 1.5 s per case
# with the first 0.5 s left out. Too short for design figures: it checks the pipeline.
name: ren2015_dlc12_smoke
description: Ren et al. (2015) gearbox on its operating curve, 6, 12 and 20 m/s, two seeds, 1.5 s (the tests' run)
base: ../assemblies/ren2015_wind_turbine_operating.yaml
set:
  loads.rotor_torque.wind.window_start: 0.5 s     # = analysis.skip: the analysed window realises the bin
  loads.rotor_torque.wind.window_end: 1.5 s      # = run.t_end
grid:
  loads.rotor_torque.wind.mean: [6 m/s, 12 m/s, 20 m/s]
  loads.rotor_torque.wind.seed: [1, 2]
run: {t_end: 1.5 s, dt: 1e-5 s, output_dt: 5e-4 s, method: rk4}
outputs:
  store: false
  channels: ["*.theta", "*.T", "loads.*", "wind.speed"]
analysis:
  skip: 0.5 s
