# A new user's scene, written from the README alone in session 14: a dark blue puck set on a white
# plate that stands up to 2 cm from where it should, the grip drawn ±3 mm off in x and y. It found
# three things (README, "A new user's puck"): a grip drawn across the fingers crashed the build,
# the crash printed a traceback, and the puck's region stayed at the fingertips after the hand let go.
format: contact-executive/scene/1
scene: puck_plate
description: put a dark blue puck on a white plate that stands up to 2 cm from where it should
draws:
  plate_offset: {polar: [0.0, 0.02]}
  puck_friction: {uniform: [0.4, 0.8]}
  grip_error: {uniform: {low: [-0.003, -0.003, 0.0], high: [0.003, 0.003, 0.0]}}
objects:
  plate:
    part: dish
    radius_m: 0.08
    rgba: [0.92, 0.92, 0.90, 1.0]
    pose: {position_m: [0.3, 0.05, 0.0], offset_m: $plate_offset}
  puck:
    part: disc
    radius_m: 0.03
    height_m: 0.022
    mass_kg: 0.1
    friction: $puck_friction
    rgba: [0.10, 0.15, 0.45, 1.0]
    pose: {position_m: [0.25, -0.2, 0.12]}
    held: {hand: right, position_m: [0.0, 0.0, 0.011], offset_m: $grip_error}
regions:
  puck: puck
  plate: plate
  table: table
skills:
  put_puck: {skill: place_on, hand: right, object: puck, onto: plate, rest_height_m: 0.008,
             retreat_m: [0.0, -0.15, 0.15]}
truths:
  puck_on_plate:
    all:
      - {contact: [puck, plate]}
      - {centred: [puck, plate], within_m: 0.025}
