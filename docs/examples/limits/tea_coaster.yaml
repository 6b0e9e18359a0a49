# A new user's scene, written from the README alone: a tea box 4 cm tall set on a 10 cm cork
# coaster that stands up to 2.5 cm from where it should (Op.1). Kept to show a limit: the box's
# tracked region is its whole silhouette carried as if flat, about a pixel off the box, and
# the coaster under it shows only a thin crescent (README, "Where it stops").
format: contact-executive/scene/1
scene: tea_coaster
description: put a tea box on a cork coaster that stands up to 2.5 cm from where it should
draws:
  coaster_offset: {polar: [0.0, 0.025]}
  box_friction: {uniform: [0.3, 0.7]}
objects:
  coaster:
    part: disc
    radius_m: 0.05
    height_m: 0.006
    mass_kg: 0.0
    rgba: [0.70, 0.52, 0.33, 1.0]
    pose: {position_m: [0.32, 0.02, 0.0], offset_m: $coaster_offset}   # its frame: the bottom centre
  tea:
    part: box
    half_extents_m: [0.04, 0.028, 0.02]
    mass_kg: 0.08
    friction: $box_friction
    rgba: [0.15, 0.55, 0.30, 1.0]
    pose: {position_m: [0.25, -0.2, 0.12]}
    held: {hand: right}
regions:
  tea: tea
  coaster: coaster
  table: table
skills:
  put_tea: {skill: place_on, hand: right, object: tea, onto: coaster, rest_height_m: 0.027,
            retreat_m: [0.0, -0.15, 0.15]}
truths:
  tea_on_coaster:
    all:
      - {contact: [tea, coaster]}
      - {centred: [tea, coaster], within_m: 0.02}
      - {upright: tea, within_deg: 5.0}
