# The paper's Experiment 2: serve a fried egg from a pan onto a dish with a spatula (Op.5 scoop,
# Op.4 lift, Op.3 place, Op.6 withdraw; shaking the pan is the recovery). The right hand holds the
# spatula, the left the pan's handle; the skills aim at the declared places (the egg at the pan's
# centre, the dish where it stands) and the camera says how far off things really are.
#
# Why scoops fail, physically: the blade's thin front edge must get under the egg's bevelled rim.
# Where friction between blade and egg drags the egg more than the pan holds it, the egg slides
# ahead of the blade until the pan's rim stops it; how soon depends on both frictions, on where
# the egg lies and on its size and bevel — all drawn per seed. An egg half on the blade tips off.
format: contact-executive/scene/1
scene: egg_spatula
description: serve a fried egg from a pan onto a dish with a spatula (Op.5, 4, 3, 6)
# The thin blade and the egg's rim need thin collision margins and a fine step: 1/480 s with 40
# iterations runs ~7x real time; 1/960 s with 150 runs ~2x and scoops less often.
physics: {physics_rate_hz: 480, control_rate_hz: 120, solver_iterations: 40}
draws:
  egg_radius: {uniform: [0.036, 0.044]}
  egg_thickness: {uniform: [0.005, 0.007]}
  egg_bevel: {uniform: [0.003, 0.008]}
  egg_taper: {uniform: [0.006, 0.012]}
  egg_mass: {uniform: [0.04, 0.06]}
  egg_offset: {polar: [0.0, 0.035]}       # where it lies from the pan's centre
  pan_friction: {uniform: [0.15, 0.7]}
  blade_friction: {uniform: [0.1, 0.5]}
  grip_offset: {uniform: [-0.004, 0.004]} # where the hand holds the handle, off the usual place [m]
objects:
  pan:
    part: pan
    friction: $pan_friction
    pose: {position_m: [0.28, 0.05, 0.0]}
    held: {hand: left, anchor: handle_end, rpy_deg: [180, 0, 90]}
  dish:
    part: dish
    pose: {position_m: [0.24, -0.26, 0.0]}
  egg:
    part: egg
    radius_m: $egg_radius
    thickness_m: $egg_thickness
    bevel_m: $egg_bevel
    taper_m: $egg_taper
    mass_kg: $egg_mass
    friction: 1.0
    pose: {relative_to: pan, position_m: [0.0, 0.0, 0.004], offset_m: $egg_offset}
  spatula:
    part: spatula
    friction: $blade_friction
    pose: {position_m: [0.21, 0.05, 0.08], rpy_deg: [0, 2.8647889756541165, 0]}
    held: {hand: right, anchor: handle, along_m: $grip_offset}   # further up or down the handle
regions:
  spatula: spatula
  spatula.blade: {object: spatula, links: [-1]}
  egg: egg
  pan: pan
  dish: dish
deformable: [egg]
skills:
  scoop: {skill: scoop, hand: right, tool: spatula, pan: pan}
  lift: {skill: lift, hand: right, tool: spatula}
  place_on_dish: {skill: tip_onto, hand: right, tool: spatula, onto: dish}
  withdraw: {skill: withdraw, hand: right, tool: spatula}
  shake_pan: {skill: shake, hand: right, tool: spatula, pan: pan, pan_hand: left}
truths:
  egg_on_spatula:
    all:
      - {contact: [egg, spatula]}
      - {not: {contact: [egg, pan]}}
      - {above: egg, z_m: 0.024}
  egg_on_dish:
    all:
      - {contact: [egg, dish]}
      - {not: {contact: [egg, spatula]}}
      - {centred: [egg, dish], within_m: 0.10}
  egg_dropped:            # it left pan, spatula and dish: it lies on the table
    any:
      - {contact: [egg, table]}
      - {below: egg, z_m: -0.01}
