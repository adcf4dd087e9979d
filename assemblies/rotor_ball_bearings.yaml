# yaml-language-server: $schema=../docs/assembly.schema.json
# The classic varying-compliance (VC) case: a rigid rotor (x, y, theta) on two deep-groove ball
# bearings of the geometry of a 6205 bearing (9 balls of 7.938 mm on a 39.04 mm pitch diameter,
# groove conformities 0.52 / 0.52; Harris, Rolling Bearing Analysis), with radial clearance,
# under gravity, turning at constant speed. With the outer race fixed the balls pass the load
# direction at f_vc = Z f_cage = Z f_s (1 - D / d_m) / 2: 107.6 Hz at 1800 rpm.
# Sources: Sunnersjo (1978), J. Sound Vib. 58:363; Fukata et al. (1985), Bull. JSME 28:1004.
name: rotor_ball_bearings
description: Rigid rotor on two 6205 deep-groove ball bearings with clearance, under gravity
options:
  gravity: on
speed: {body: rotor, value: 1800 rpm}
bodies:
  rotor: {type: Inertia, mass: 20 kg, inertia: 0.05 kg*m^2, dofs: [x, y, theta]}   # assumed: small test rotor
connectors:
  bearing_left:  {part: bearings.deep_groove_6205, body: rotor}
  bearing_right: {part: bearings.deep_groove_6205, body: rotor}
