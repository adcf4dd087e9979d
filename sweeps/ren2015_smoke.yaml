# A small sweep for the tests and a first try: the wind turbine gearbox of Ren et al. (2015) for
# 50 ms at two mean winds and two seeds, and one case made to diverge on purpose (an RK4 step of
# 0.2 ms, far beyond the stability limit of the stiff rolling bearings: it reports
# "diverged at t = 0.001 s: ...", and the other cases complete).
#
#   gearnet sweep ren2015_smoke              # -> ren2015_smoke.parquet in the current folder
name: ren2015_smoke
description: Ren et al. (2015) gearbox, 50 ms at 8 and 12 m/s with two seeds, and a case that diverges
base: ../assemblies/ren2015_wind_turbine.yaml
set:
  loads.rotor_torque.wind.window_start: 0.01 s     # = analysis.skip: the analysed window realises the bin
  loads.rotor_torque.wind.window_end: 0.05 s      # = run.t_end
  loads.rotor_torque.wind.class: A
grid:
  loads.rotor_torque.wind.mean: [8 m/s, 12 m/s]
  loads.rotor_torque.wind.seed: [1, 2]
cases:
  - label: step too large (diverges on purpose)
    loads.rotor_torque.wind.mean: 12 m/s
    loads.rotor_torque.wind.seed: 1
    run: {dt: 2e-4 s, output_dt: 2e-4 s}
run: {t_end: 0.05 s, dt: 1e-5 s, output_dt: 5e-5 s, method: rk4}
outputs:
  store: true
analysis:
  skip: 0.01 s
