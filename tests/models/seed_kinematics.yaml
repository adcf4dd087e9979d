# The gearbox of Ren et al. (2015) (docs/model.md) for its
# kinematics (docs/model.md section 5): the carrier is driven at the rated 17 rpm, the ring is held,
# the sun drives gear 1 through a shaft, gear 2 and gear 3 sit on one shaft, gear 4 turns the
# generator.
# From the paper's Table 1: teeth, modules, pressure and helix angles.
# Assumed (not in the paper; the same choices as library/ren2015.yaml): face widths, helix hands,
# the ring's outer diameter, the carrier plate; masses and inertias follow from these blanks.
# Assumed stiffnesses (shafts, planet bearings, ring support) of a multi-megawatt gearbox, and
# mesh stiffness from ISO 6336-1. The kinematics do not depend on any of the assumed values.
# Torsion-only except the planets: a planet needs its translations, since its bearing is the only
# path between the carrier and the rest of the stage (a planet bearing has no theta: that would
# tie the planet's nominal speed to the carrier's).
name: seed_kinematics
options:
  gravity: off
  dofs: [theta]
speed: {body: stage1.carrier, value: 17 rpm}
stages:
  stage1:
    planets: 3
    sun:     {teeth: 27,  module: 12 mm, pressure_angle: 22.5 deg, face_width: 250 mm}
    planet:  {teeth: 48,  module: 12 mm, pressure_angle: 22.5 deg, face_width: 250 mm, bore_diameter: 200 mm,
              dofs: [x, y, theta]}
    ring:    {teeth: 123, module: 12 mm, pressure_angle: 22.5 deg, face_width: 250 mm, outer_diameter: 1700 mm}
    carrier: {diameter: 1100 mm, width: 250 mm}
    sun_mesh:  {damping_ratio: 0.05}
    ring_mesh: {damping_ratio: 0.05}
    planet_bearing: {stiffness: {x: 5e9 N/m, y: 5e9 N/m}}
    ring_support: {stiffness: {theta: 1e10 N*m/rad}}   # the ring is held in the housing
bodies:
  gear1: {type: Gear, teeth: 104, module: 10 mm, helix_angle: 13.5 deg, hand: left,
          pressure_angle: 22.5 deg, face_width: 200 mm, bore_diameter: 300 mm}
  gear2: {type: Gear, teeth: 23, module: 10 mm, helix_angle: 13.5 deg, hand: right,
          pressure_angle: 22.5 deg, face_width: 200 mm}
  gear3: {type: Gear, teeth: 98, module: 6.5 mm, helix_angle: 15 deg, hand: right,
          pressure_angle: 20 deg, face_width: 150 mm, bore_diameter: 200 mm}
  gear4: {type: Gear, teeth: 25, module: 6.5 mm, helix_angle: 15 deg, hand: left,
          pressure_angle: 20 deg, face_width: 150 mm}
connectors:
  sun_shaft:          {type: Shaft, between: [stage1.sun, gear1], stiffness: 5e7 N*m/rad}
  intermediate_shaft: {type: Shaft, between: [gear2, gear3], stiffness: 2e7 N*m/rad}
  intermediate_mesh:  {type: Mesh, between: [gear1, gear2]}
  high_speed_mesh:    {type: Mesh, between: [gear3, gear4]}
