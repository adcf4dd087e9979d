# yaml-language-server: $schema=../docs/assembly.schema.json
# A three-stage wind turbine drivetrain on linear bearings (42 DOF): the gear geometry of
# Ren et al. (2015) Table 1 (one planetary stage with three planets, two helical stages),
# rotor hub and generator rotor as torsional inertias. The linear-bearing counterpart of
# assemblies/ren2015_wind_turbine.yaml; used by the benchmarks and as a starting point.
# Values not in the paper are assumed round numbers of a ~2 MW drivetrain, noted beside them.
name: three_stage_linear
description: Planetary + two helical stages on linear bearings, hub and generator inertias
options:
  gravity: on
speed: {body: hub, value: 17 rpm}          # rated rotor speed of the paper
bodies:
  hub:       {type: Inertia, inertia: 4.0e6 kg*m^2}   # assumed: 2 MW rotor, ~R 40 m
  gear1:     {part: ren2015.gear1}
  gear2:     {part: ren2015.gear2}
  gear3:     {part: ren2015.gear3}
  gear4:     {part: ren2015.gear4}
  generator: {type: Inertia, inertia: 90 kg*m^2}      # assumed: ~2 MW generator rotor
stages:
  stage1:
    planets: 3
    sun:     {part: ren2015.sun}
    ring:    {part: ren2015.ring}
    planet:  {part: ren2015.planet}
    carrier: {mass: 2500 kg, inertia: 600 kg*m^2}      # assumed: cast carrier of a 2 MW stage
    sun_mesh:  {varying_stiffness: rectangular, transmission_error: {amplitude: 10 um}}
    ring_mesh: {varying_stiffness: rectangular, transmission_error: {amplitude: 10 um}}
    planet_bearing:  {part: supports.radial_axial_stiff}
    sun_support:     {part: supports.radial_axial_stiff}
    carrier_support: {part: supports.radial_axial_stiff}
    ring_support:                                      # the ring held in the housing (assumed stiff)
      stiffness: {x: 2.0e9 N/m, y: 2.0e9 N/m, z: 1.0e9 N/m, theta: 1.0e10 N*m/rad}
      damping:   {x: 2.0e4 N*s/m, y: 2.0e4 N*s/m, z: 1.0e4 N*s/m, theta: 1.0e5 N*m*s/rad}
connectors:
  main_shaft:         {type: Shaft, between: [hub, stage1.carrier], stiffness: 2.0e8 N*m/rad, damping_ratio: 0.02}
  sun_shaft:          {type: Shaft, between: [stage1.sun, gear1], stiffness: 5.0e8 N*m/rad, damping_ratio: 0.02}
  intermediate_shaft: {type: Shaft, between: [gear2, gear3], stiffness: 5.0e7 N*m/rad, damping_ratio: 0.02}
  generator_shaft:    {type: Shaft, between: [gear4, generator], stiffness: 5.0e6 N*m/rad, damping_ratio: 0.02}
  mesh12:
    type: Mesh
    between: [gear1, gear2]
    varying_stiffness: rectangular
    transmission_error: {amplitude: 10 um}
  mesh34:
    type: Mesh
    between: [gear3, gear4]
    center_line_angle: 90 deg
    varying_stiffness: rectangular
    transmission_error: {amplitude: 5 um}
  bearing1: {part: supports.radial_axial_stiff, body: gear1}
  bearing2: {part: supports.radial_axial_stiff, body: gear2}
  bearing3: {part: supports.radial_axial_stiff, body: gear3}
  bearing4: {part: supports.radial_axial_stiff, body: gear4}
loads:
  rotor_torque:     {type: Torque, body: hub, value: 1.1e6 N*m, sense: driving}   # ~2 MW at 17 rpm
  generator_torque: {type: Torque, body: generator, value: balance}
