# yaml-language-server: $schema=../docs/assembly.schema.json
# One helical pair on linear bearings: the high-speed stage geometry of Ren et al. (2015),
# gear 3 (98 teeth) driving gear 4 (25 teeth), m_n 6.5 mm, helix 15 deg, alpha_n 20 deg.
# Torque, speed and bearing values are assumed round numbers of a multi-megawatt high-speed stage.
name: helical_pair
description: One helical pair (gear 3 driving gear 4) on linear bearings, x y z theta each
options:
  gravity: on
speed: {body: gear3, value: 427.1 rpm}   # the intermediate shaft speed of Ren et al. (2015) (docs/model.md section 5)
bodies:
  gear3: {part: ren2015.gear3}
  gear4: {part: ren2015.gear4}
connectors:
  mesh34:
    type: Mesh
    between: [gear3, gear4]
    center_line_angle: 0 deg        # gear 4 beside gear 3 on +x
    damping_ratio: 0.05             # docs/model.md section 2: typically 0.03 - 0.1
    varying_stiffness: rectangular  # from the transverse contact ratio
    transmission_error: {mean: 0 um, amplitude: 5 um}
  bearing3: {part: supports.radial_axial_stiff, body: gear3}
  bearing4: {part: supports.radial_axial_stiff, body: gear4}
loads:
  input:     {type: Torque, body: gear3, value: 50 kN*m, sense: driving}
  generator: {type: Torque, body: gear4, value: balance}
