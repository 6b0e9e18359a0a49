# A new user's scene, written from the README alone in session 14: a red can 9 cm tall stood on a
# pale coaster that stands up to 2 cm from where it should. Its tracked region was its silhouette
# in the hand at t = 0, sides and all, carried as if flat: on the coaster it reached past the can
# (1 of 20 vouched for); drawn from the cylinder's hull at its pose since session 15 (README, "A new
# user's can").
format: contact-executive/scene/1
scene: can_coaster
description: stand a red can on a pale coaster that stands up to 2 cm from where it should
draws:
  coaster_offset: {polar: [0.0, 0.02]}
  grip_error: {uniform: {low: [-0.003, -0.003, -0.005], high: [0.003, 0.003, 0.005]}}
objects:
  coaster:
    part: dish
    radius_m: 0.06
    thickness_m: 0.005
    rgba: [0.85, 0.85, 0.75, 1.0]
    pose: {position_m: [0.3, 0.05, 0.0], offset_m: $coaster_offset}
  can:
    part: cylinder
    radius_m: 0.03
    height_m: 0.09
    mass_kg: 0.15
    rgba: [0.75, 0.1, 0.1, 1.0]
    pose: {position_m: [0.25, -0.2, 0.15]}
    held: {hand: right, position_m: [0.0, 0.0, 0.06], offset_m: $grip_error}
regions:
  can: can
  coaster: coaster
  table: table
skills:
  put_can: {skill: place_on, hand: right, object: can, onto: coaster, rest_height_m: 0.006,
            retreat_m: [0.0, -0.15, 0.15]}
truths:
  can_on_coaster:
    all:
      - {contact: [can, coaster]}
      - {centred: [can, coaster], within_m: 0.025}
      - {upright: can, within_deg: 10.0}
