# A new daily task's scene, in YAML only: put a printed pocket notebook on a tray (Op.1). The right
# hand holds the notebook by its middle, the fingers across its 7 cm width (a Panda opens 8 cm);
# the tray stands up to 3 cm off its declared place. The tray's inside is 1.7 cm wider than the
# notebook on every side, so an aim 2 cm off lands the notebook on the rim, tilted: the camera
# sees it over the tray but off centre, and the aim moves by δ.
format: contact-executive/scene/1
scene: notebook_tray
description: put a printed notebook on a tray (Op.1)
physics: {physics_rate_hz: 240, control_rate_hz: 120, solver_iterations: 50}
draws:
  tray_offset: {polar: [0.0, 0.03]}
  notebook_mass: {uniform: [0.1, 0.3]}
  notebook_friction: {uniform: [0.3, 0.8]}
objects:
  tray:
    part: tray
    half_extents_m: [0.07, 0.055]
    thickness_m: 0.004
    rim_height_m: 0.015
    mass_kg: 0.0              # fixed on the table
    friction: 0.5
    rgba: [0.35, 0.45, 0.55, 1.0]
    pose: {position_m: [0.30, 0.0, 0.0], offset_m: $tray_offset}
  notebook:
    part: box
    half_extents_m: [0.05, 0.035, 0.008]
    mass_kg: $notebook_mass
    friction: $notebook_friction
    texture: textures/notebook_cover.png
    pose: {position_m: [0.25, -0.2, 0.12]}
    held: {hand: right}        # at its centre, the tool pointing down
places:
  aside: [0.30, -0.15, 0.0]   # where taking it off the tray sets it down, in the camera's view
regions:
  notebook: notebook
  tray: tray
  table: table
skills:
  put_on_tray: {skill: place_on, hand: right, object: notebook, onto: tray, rest_height_m: 0.014,
                retreat_m: [0.0, -0.15, 0.15]}    # out of the camera's way: the hand would hide the notebook
  take_off_tray: {skill: take_off, hand: right, object: notebook, to: aside, rest_height_m: 0.009,
                  retreat_m: [0.0, -0.15, 0.15]}
truths:
  notebook_on_tray:           # flat inside the tray, on its floor
    all:
      - {contact: [notebook, tray]}
      - {upright: notebook, within_deg: 3.0}
      - {centred: [notebook, tray], within_m: 0.025}
      - {below: notebook, z_m: 0.016}
