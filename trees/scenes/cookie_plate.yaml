# A new daily task's scene, in YAML only: serve a cookie from a baking pan onto a plate with a
# turner (Op.5 scoop, Op.4 lift, Op.3 place, Op.6 withdraw; shaking the pan is the recovery).
# The cookie is rigid, thicker than the egg and its bevel shallower; the pan is wider and
# lower-rimmed than the egg's, the plate white. Its region is cut anew from its colours each frame
# (``deformable``), as the egg's is: pushed and carried by the turner, a region tracked as a plane
# lying still would be left behind.
format: contact-executive/scene/1
scene: cookie_plate
description: serve a cookie from a baking pan onto a plate with a turner (Op.5, 4, 3, 6)
physics: {physics_rate_hz: 480, control_rate_hz: 120, solver_iterations: 40}
draws:
  cookie_radius: {uniform: [0.03, 0.036]}
  cookie_bevel: {uniform: [0.003, 0.006]}
  cookie_mass: {uniform: [0.015, 0.03]}
  cookie_offset: {polar: [0.0, 0.035]}
  pan_friction: {uniform: [0.2, 0.7]}
  blade_friction: {uniform: [0.1, 0.4]}
  grip_offset: {uniform: [-0.004, 0.004]}
objects:
  pan:
    part: pan
    radius_m: 0.14
    bottom_thickness_m: 0.004
    rim_height_m: 0.02
    rim_lean_rad: 0.5
    handle_length_m: 0.14
    mass_kg: 0.9
    friction: $pan_friction
    rgba: [0.32, 0.3, 0.33, 1.0]
    pose: {position_m: [0.28, 0.07, 0.0]}
    held: {hand: left, anchor: handle_end, rpy_deg: [180, 0, 90]}
  plate:
    part: dish
    radius_m: 0.09
    rgba: [0.95, 0.95, 0.92, 1.0]
    pose: {position_m: [0.24, -0.26, 0.0]}
  cookie:
    part: bevelled_disc
    radius_m: $cookie_radius
    thickness_m: 0.008
    bevel_m: $cookie_bevel
    taper_m: 0.004
    mass_kg: $cookie_mass
    friction: 0.8
    pose: {relative_to: pan, position_m: [0.0, 0.0, 0.004], offset_m: $cookie_offset}
  turner:
    part: spatula
    friction: $blade_friction
    rgba: [0.2, 0.7, 0.9, 1.0]   # light blue: far in colour from the dark pan and the brown cookie (the tracker and the votes need it)
    pose: {position_m: [0.21, 0.07, 0.08], rpy_deg: [0, 2.8647889756541165, 0]}
    held: {hand: right, anchor: handle, along_m: $grip_offset}   # further up or down the handle
deformable: [cookie]
regions:
  turner.blade: {object: turner, links: [-1]}
  cookie: cookie
  pan: pan
  plate: plate
skills:
  scoop: {skill: scoop, hand: right, tool: turner, pan: pan, food_radius_m: 0.033}
  lift: {skill: lift, hand: right, tool: turner}
  put_on_plate: {skill: tip_onto, hand: right, tool: turner, onto: plate}
  withdraw: {skill: withdraw, hand: right, tool: turner}
  shake_pan: {skill: shake, hand: right, tool: turner, pan: pan, pan_hand: left}
truths:
  cookie_on_plate:
    all:
      - {contact: [cookie, plate]}
      - {not: {contact: [cookie, turner]}}
      - {centred: [cookie, plate], within_m: 0.09}
  cookie_dropped:
    any:
      - {contact: [cookie, table]}
      - {below: cookie, z_m: -0.01}
