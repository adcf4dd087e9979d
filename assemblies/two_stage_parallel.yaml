# yaml-language-server: $schema=../docs/assembly.schema.json
# Two helical stages with shafts and inertias at both ends: the intermediate and high-speed
# stages of Ren et al. (2015) (gears 1-4, Table 1), driven by an input inertia through a
# torsional shaft and loaded by a generator rotor at the other end. Gears 2 and 3 sit on one
# intermediate shaft. Shaft stiffnesses, inertias and torques are assumed round numbers of a
# multi-megawatt drivetrain (provenance beside each value).
name: two_stage_parallel
description: Two helical stages, shafts, an input inertia and a generator inertia
options:
  gravity: on
speed: {body: input, value: 94.43 rpm}    # the sun speed of Ren et al. (2015) (docs/model.md section 5)
bodies:
  input:     {type: Inertia, inertia: 2000 kg*m^2}     # assumed: low-speed coupling and shaft
  gear1:     {part: ren2015.gear1}
  gear2:     {part: ren2015.gear2}
  gear3:     {part: ren2015.gear3}
  gear4:     {part: ren2015.gear4}
  generator: {type: Inertia, inertia: 90 kg*m^2}       # assumed: ~2 MW generator rotor
connectors:
  input_shaft:        {type: Shaft, between: [input, gear1], stiffness: 2.0e8 N*m/rad, damping_ratio: 0.02}
  intermediate_shaft: {type: Shaft, between: [gear2, gear3], stiffness: 5.0e7 N*m/rad, damping_ratio: 0.02}
  generator_shaft:    {type: Shaft, between: [gear4, generator], stiffness: 5.0e6 N*m/rad, damping_ratio: 0.02}
  mesh12:
    type: Mesh
    between: [gear1, gear2]
    center_line_angle: 0 deg
    varying_stiffness: rectangular
    transmission_error: {amplitude: 10 um}
  mesh34:
    type: Mesh
    between: [gear3, gear4]
    center_line_angle: 90 deg      # the high-speed pinion above the intermediate shaft
    varying_stiffness: rectangular
    transmission_error: {amplitude: 5 um}
  bearing1: {part: supports.radial_axial_stiff, body: gear1}
  bearing2: {part: supports.radial_axial_stiff, body: gear2}
  bearing3: {part: supports.radial_axial_stiff, body: gear3}
  bearing4: {part: supports.radial_axial_stiff, body: gear4}
loads:
  rotor_torque:     {type: Torque, body: input, value: 200 kN*m, sense: driving}   # ~2 MW at 94 rpm
  generator_torque: {type: Torque, body: generator, value: balance}
