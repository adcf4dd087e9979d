# yaml-language-server: $schema=../docs/assembly.schema.json
# Lin & Parker (1999), "Analytical characterization of the unique properties of planetary gear
# free vibration", J. Vib. Acoust. 121:316-321: the example planetary stage of their Table 1.
# Planar (x, y, theta), coordinates in the carrier frame, carrier at rest (Omega_c = 0).
# Natural frequencies published for 3 planets (docs/model.md section 7):
#   rotational 0, 1475.7, 1930.3, 2658.3, 7462.8, 11775.3 Hz
#   translational (double) 743.2, 1102.4, 1896.0, 2276.4, 6986.3, 9647.9 Hz
#   planet modes (N - 3 times, N >= 4) 1808.2, 5963.8, 6981.7 Hz
# They also compute 6 planets (--set stages.stage1.planets=6): on these base radii only 5 fit, and
# a stage without teeth counts is a lumped model, so gearnet accepts it with a warning.
# Lin & Parker give I / r^2 (kg); the inertias below are (I / r^2) r_b^2 with the base radius r_b.
name: lin_parker_1999
description: Lin & Parker (1999) example planetary stage, 3 planets
options:
  gravity: off
  dofs: [x, y, theta]
stages:
  stage1:
    planets: 3
    sun:     {mass: 0.4 kg,  inertia: 0.39 kg * (38.7 mm)**2,   base_radius: 38.7 mm,  pressure_angle: 24.6 deg}
    ring:    {mass: 2.35 kg, inertia: 3.00 kg * (137.5 mm)**2,  base_radius: 137.5 mm, pressure_angle: 24.6 deg}
    planet:  {mass: 0.66 kg, inertia: 0.61 kg * (50.15 mm)**2,  base_radius: 50.15 mm, pressure_angle: 24.6 deg}
    carrier: {mass: 5.43 kg, inertia: 6.29 kg * (88.4 mm)**2,   radius: 88.4 mm}
    # Lin & Parker's frequencies are for a constant mean mesh stiffness (also the default here: no teeth counts)
    sun_mesh:  {stiffness: 5e8 N/m, damping: 0, varying_stiffness: constant}
    ring_mesh: {stiffness: 5e8 N/m, damping: 0, varying_stiffness: constant}
    planet_bearing: {stiffness: {x: 1e8 N/m, y: 1e8 N/m}}
    sun_support:     {stiffness: {x: 1e8 N/m, y: 1e8 N/m}}
    carrier_support: {stiffness: {x: 1e8 N/m, y: 1e8 N/m}}
    # torsional support 1e9 N/m on u = r_b theta: k_theta = 1e9 N/m * r_b^2
    ring_support:    {stiffness: {x: 1e8 N/m, y: 1e8 N/m, theta: 1e9 N/m * (137.5 mm)**2 / rad}}
