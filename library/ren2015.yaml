# yaml-language-server: $schema=../docs/library.schema.json
# Gears of Ren, Zhou & Wen (2015), Table 1 (teeth, modules, pressure and helix angles).
# The paper gives only this tooth geometry. Face widths and helix hands are assumed here:
# face width about 0.2 - 0.35 of the pitch diameter of the pinion, a usual proportion for
# multi-megawatt gearbox stages (assumed); hands opposite within each helical pair so that
# gear 2 and gear 3 on the intermediate shaft push axially against each other (assumed, the
# usual choice to cancel intermediate-shaft thrust). Mass and inertia follow from the blank
# (disc of the pitch diameter, steel 7850 kg/m^3) unless given.
parts:
  sun:    {type: Sun,    teeth: 27,  module: 12 mm, pressure_angle: 22.5 deg, face_width: 250 mm}
  planet: {type: Planet, teeth: 48,  module: 12 mm, pressure_angle: 22.5 deg, face_width: 250 mm, bore_diameter: 200 mm}
  ring:   {type: Ring,   teeth: 123, module: 12 mm, pressure_angle: 22.5 deg, face_width: 250 mm, outer_diameter: 1700 mm}
  gear1:  {type: Gear, teeth: 104, module: 10 mm, pressure_angle: 22.5 deg, helix_angle: 13.5 deg, hand: left,  face_width: 200 mm, bore_diameter: 300 mm}
  gear2:  {type: Gear, teeth: 23,  module: 10 mm, pressure_angle: 22.5 deg, helix_angle: 13.5 deg, hand: right, face_width: 200 mm}
  gear3:  {type: Gear, teeth: 98,  module: 6.5 mm, pressure_angle: 20 deg,  helix_angle: 15 deg,   hand: right, face_width: 150 mm, bore_diameter: 200 mm}
  gear4:  {type: Gear, teeth: 25,  module: 6.5 mm, pressure_angle: 20 deg,  helix_angle: 15 deg,   hand: left,  face_width: 150 mm}
