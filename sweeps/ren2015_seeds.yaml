# The wind turbine gearbox of Ren et al. (2015) in normal turbulence, as an IEC 61400-1 power
# production load case (DLC 1.2-like): mean wind speeds 8, 10 and 12 m/s at hub height, six
# turbulence seeds each, 630 s per case, 600 s analysed (18 cases, about 2.6 core-hours at the
# measured real-time factor: README, "Sweeps").
#
#   gearnet sweep ren2015_seeds                      # a local cluster, one worker per core
#   gearnet sweep ren2015_seeds --scheduler tcp://host:8786
#
# Every case: the assembly of assemblies/ren2015_wind_turbine.yaml with its wind series made as
# long as the run (the assembly's own series is 120 s; a series is held at its last value beyond
# its end). The table (ren2015_seeds.parquet) holds the mean, standard deviation, minimum, maximum
# and RMS over 30 s to 630 s of the torsional DOFs, the mesh forces, the bearing forces and shaft
# torques, the loads and the wind speed. The samples are taken every 0.5 ms (1 kHz Nyquist: the
# high-speed mesh at 697.5 Hz is resolved, its harmonics are not).
name: ren2015_seeds
description: Ren et al. (2015) gearbox, normal turbulence at 8, 10 and 12 m/s, six seeds each, 600 s analysed
base: ../assemblies/ren2015_wind_turbine.yaml
set:
  loads.rotor_torque.wind.duration: 630 s
  loads.rotor_torque.wind.window_start: 30 s     # = analysis.skip: the analysed 600 s realise the bin
  loads.rotor_torque.wind.window_end: 630 s      # = run.t_end
grid:
  loads.rotor_torque.wind.mean: [8 m/s, 10 m/s, 12 m/s]
  loads.rotor_torque.wind.seed: [1, 2, 3, 4, 5, 6]
run: {t_end: 630 s, dt: 1e-5 s, output_dt: 5e-4 s, method: rk4}
outputs:
  store: false
  channels: ["*.theta", "*.force", "*.F[xyz]", "*.T", "loads.*", "wind.speed"]
analysis:
  skip: 30 s
