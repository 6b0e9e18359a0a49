format: contact-executive/scene/1
scene: soap_dish
description: drop a bar of soap onto a soap dish
draws:
  dish_offset: {polar: [0.0, 0.02]}
objects:
  dish:
    part: tray
    half_extents_m: [0.06, 0.08]
    rim_height_m: 0.012
    rgba: [0.3, 0.6, 0.55, 1.0]
    pose: {position_m: [0.3, 0.0, 0.0], offset_m: $dish_offset}
  cup:                         # a part kind from this package (cup_part.py), standing by
    part: cup
    radius_m: 0.03
    pose: {position_m: [0.32, 0.15, 0.0]}
  soap:
    part: box
    half_extents_m: [0.045, 0.03, 0.012]   # 6 cm across the fingers (a Panda opens 8)
    mass_kg: 0.1
    rgba: [0.95, 0.75, 0.8, 1.0]
    pose: {position_m: [0.25, -0.2, 0.12]}
    held: {hand: right}
regions:
  cup: cup
  soap: soap
  dish: dish
  table: table
skills:
  drop_soap: {skill: drop_onto, hand: right, object: soap, onto: dish, height_m: 0.04}
truths:
  soap_in_dish:
    all:
      - {contact: [soap, dish]}
      - {centred: [soap, dish], within_m: 0.035}
      - {upright: soap, within_deg: 5.0}
  cup_standing:                # the cup the package builds stands where it was put
    all:
      - {upright: cup, within_deg: 2.0}
      - {at_rest: cup, below_m_s: 0.01}
