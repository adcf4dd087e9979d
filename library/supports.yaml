# yaml-language-server: $schema=../docs/library.schema.json
# Linear support parts (Bearing connectors). Give `body` (and `other`) where they are used.
# Stiffnesses are typical of large cylindrical / tapered roller bearings of a multi-megawatt
# gearbox (order 1e9 N/m radial, a few 1e8 N/m axial; assumed), damping about 1e-5 s times
# the stiffness (assumed: stiffness-proportional damping of a few percent at the shaft modes).
parts:
  radial_axial_stiff:
    type: Bearing
    stiffness: {x: 1.0e9 N/m, y: 1.0e9 N/m, z: 5.0e8 N/m}
    damping:   {x: 1.0e4 N*s/m, y: 1.0e4 N*s/m, z: 5.0e3 N*s/m}
  radial_stiff:
    type: Bearing
    stiffness: {x: 1.0e9 N/m, y: 1.0e9 N/m}
    damping:   {x: 1.0e4 N*s/m, y: 1.0e4 N*s/m}
