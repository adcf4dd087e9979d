# The Ren et al. (2015) gearbox as a variable-speed 2 MW turbine across its operating range: four
# mean winds from near cut-in to well above rated, 2 s each. Every case runs at its own operating
# point: the rotor speed and the mean rotor and generator torques follow the operating curve of
# assemblies/ren2015_wind_turbine_operating.yaml (4 m/s: 9 rpm, the minimum speed; 8 m/s: 14.3 rpm,
# the optimal tip-speed ratio; 12 and 20 m/s: 17 rpm, rated power), the generator k omega^2 below
# rated and constant power above (docs/model.md section 14).
#
#   gearnet sweep ren2015_operating_smoke          # -> ren2015_operating_smoke.parquet
#
# A full sweep from cut-in to cut-out lists its winds from 3.5 m/s to 25 m/s (both ends run).
name: ren2015_operating_smoke
description: Ren et al. (2015) gearbox on its operating curve, 2 s at 4, 8, 12 and 20 m/s
base: ../assemblies/ren2015_wind_turbine_operating.yaml
set:
  loads.rotor_torque.wind.window_start: 0.5 s     # = analysis.skip: the analysed window realises the bin
  loads.rotor_torque.wind.window_end: 2 s      # = run.t_end
grid:
  loads.rotor_torque.wind.mean: [4 m/s, 8 m/s, 12 m/s, 20 m/s]
run: {t_end: 2 s, dt: 1e-5 s, output_dt: 5e-4 s, method: rk4}
outputs:
  store: false
  channels: ["hub.theta", "generator.theta", "*.T", "loads.*", "wind.speed"]
analysis:
  skip: 0.5 s
