# Op.1: put a lid on a pot. The right hand holds the lid by its knob; the pot stands up to 3 cm
# off its declared place (the draw pot_offset, which the robot does not know): the skill aims at
# the declared place, the camera's δ corrects the aim. The lid fails physically when its rim ring
# lands on the pot's wall and sits tilted on it.
format: contact-executive/scene/1
scene: lid_on_pan
description: put a lid on a pot (Op.1)
physics: {physics_rate_hz: 240, control_rate_hz: 120, solver_iterations: 50}
draws:                      # in this order, from the run's seed
  pot_offset: {polar: [0.0, 0.03]}
  lid_mass: {uniform: [0.3, 1.0]}
  grip_force: {uniform: [9.0, 16.0]}    # the pull at which the lid slips out of the hand [N]
arms:
  right: {grip_force_n: $grip_force}
objects:
  pot:
    part: pan
    radius_m: 0.09
    bottom_thickness_m: 0.006
    rim_height_m: 0.08
    rim_lean_rad: 0.0
    handle_length_m: 0.0
    mass_kg: 1.5
    friction: 0.8
    rgba: [0.75, 0.2, 0.15, 1.0]
    segments: 14
    pose: {position_m: [0.30, 0.0, 0.0], offset_m: $pot_offset}
  lid:
    part: lid
    mass_kg: $lid_mass
    pose: {position_m: [0.25, -0.2, 0.18]}
    held: {hand: right, anchor: knob}
places:
  aside: [0.30, -0.24, 0.0]   # where Op.2 sets the lid down
regions:
  lid: lid
  pot: pot
  table: table
skills:
  place_lid: {skill: place_on, hand: right, object: lid, onto: pot, rest_height_m: 0.078, approach_m: 0.052,
              rise_first_m: 0.04, retreat_m: [0.0, -0.15, 0.11]}   # clear of the knob, then out of the camera's way
  take_lid_off: {skill: take_off, hand: right, object: lid, to: aside}
  grip_harder: {skill: grip_harder, hand: right, object: lid}
truths:                     # evaluation only: the simulator's state
  lid_seated:
    all:
      - {centred: [lid, pot], within_m: 0.006}
      - {upright: lid, within_deg: 3.0}
      - {contact: [lid, pot]}
  lid_off:
    all:
      - {not: {contact: [lid, pot]}}
      - {farther: [lid, pot], beyond_m: 0.19}
