# Rolling-element bearing parts (RollingBearing connectors). Give `body` (and `other`) where used.
parts:
  deep_groove_6205:
    # SKF 6205: 9 balls, D = 7.938 mm (5/16 in), pitch diameter 39.04 mm, groove conformities
    # f_i = f_o = 0.52 (Harris, Rolling Bearing Analysis, 5th ed., example bearing); K_c by Hertz
    # from this geometry. Clearance 10 um: a C3-class radial internal clearance is 11-25 um
    # (ISO 5753-1); 10 um is assumed as a light-clearance case. Damping 1000 N s/m assumed
    # (lubricated small ball bearings: a few hundred to a few thousand N s/m).
    type: RollingBearing
    kind: ball
    elements: 9
    element_diameter: 7.938 mm
    pitch_diameter: 39.04 mm
    inner_conformity: 0.52
    outer_conformity: 0.52
    clearance: 10 um
    damping: {x: 1000 N*s/m, y: 1000 N*s/m}
