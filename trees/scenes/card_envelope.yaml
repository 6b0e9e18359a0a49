# A new daily task's scene, in YAML only: slide a card into an envelope held in the other hand
# (Op.7, Alg. 2). The envelope is a folder part — a back sheet, a front sheet sprung open at the
# opening, a lip — smaller and whiter than the file's folder; the card is rigid and slips in a
# grip that gives at 6 N. Each envelope's set-up is skewed as the folders of file_folder are.
format: contact-executive/scene/1
scene: card_envelope
description: slide a card into an envelope held in the other hand (Op.7)
physics: {physics_rate_hz: 480, control_rate_hz: 120, solver_iterations: 40}
draws:
  edge_offset: {uniform: [-0.01, 0.01]}
  gap: {uniform: [0.003, 0.008]}
  twist: {uniform: [-3.0, 3.0]}
  grip_jitter: {uniform: {low: [-0.002, -0.002], high: [0.002, 0.002]}}
arms:
  left: {mount_m: [0.05, 0.65], yaw_deg: -74.5, grip_force_n: 30}
  right: {mount_m: [0.05, -0.7], yaw_deg: 74.5, grip_force_n: 6}
objects:
  envelope:
    part: folder
    width_m: 0.19
    length_m: 0.20
    lip_m: 0.02
    gap_m: $gap
    rgba: [0.93, 0.9, 0.82, 1.0]
    pose: {position_m: [0.28, -0.02, 0.16], offset_m: [0, 0, $edge_offset], rpy_deg: [$twist, 0, 0]}
    held: {hand: left, position_m: [0, 0.18, 0], rpy_deg: [90, 0, 0]}    # pinched across, from +y
  card:
    part: box
    half_extents_m: [0.07, 0.08, 0.0004]     # a postcard
    mass_kg: 0.01
    friction: 0.3
    rgba: [0.8, 0.15, 0.35, 1.0]
    pose: {position_m: [0.28, -0.15, 0.18]}
    held: {hand: right, position_m: [0, -0.07, 0], rpy_deg: [90, 0, 180], offset_m: $grip_jitter}   # from -y
regions:
  card: card
  envelope: envelope
skills:
  slide_in: {skill: insert, hand: right, object: card, entry: envelope, lead_m: 0.15, slide_m: 0.18}
truths:
  card_inside: {mutual: [card, envelope]}
