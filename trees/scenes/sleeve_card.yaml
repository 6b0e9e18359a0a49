# Op.8 (Alg. 2): slide a sleeve over a card held in the other hand — the moving object goes
# around the still one. The right hand holds the sleeve (a folder turned round, its opening
# leading); the card is rigid and slips in a grip that gives at a few newtons instead of being
# forced through a sheet. The card's set-up is skewed as the folder's is in file_folder.
format: contact-executive/scene/1
scene: sleeve_card
description: slide a sleeve over a card held in the other hand (Op.8)
physics: {physics_rate_hz: 480, control_rate_hz: 120, solver_iterations: 40}
draws:
  edge_offset: {uniform: [-0.012, 0.012]}
  gap: {uniform: [0.002, 0.010]}
  twist: {uniform: [-3.0, 3.0]}
  grip_jitter: {uniform: {low: [-0.002, -0.002], high: [0.002, 0.002]}}
arms:
  left: {mount_m: [0.05, 0.65], yaw_deg: -74.48451336700703, grip_force_n: 30}
  right: {mount_m: [0.05, -0.7], yaw_deg: 74.48451336700703, grip_force_n: 8}
objects:
  sleeve:
    part: folder
    width_m: 0.24
    length_m: 0.30
    gap_m: $gap
    pose: {position_m: [0.28, -0.07, 0.18], rpy_deg: [0, 0, 180]}
    held: {hand: right, position_m: [0, 0.28, 0], rpy_deg: [90, 0, 0], offset_m: $grip_jitter}   # from -y
  card:
    part: box
    half_extents_m: [0.09, 0.13, 0.0005]
    mass_kg: 0.03
    friction: 0.3
    rgba: [0.95, 0.8, 0.15, 1.0]
    pose: {position_m: [0.28, 0.11, 0.16], offset_m: [0, 0, $edge_offset], rpy_deg: [$twist, 0, 0],
           pivot_m: [0, -0.13, 0]}      # twisted about its entry edge
    held: {hand: left, position_m: [0, 0.11, 0], rpy_deg: [90, 0, 0]}    # pinched across, from +y
places:
  entry: [0.28, -0.02, 0.16]     # the card's entry edge, middle
regions:
  sleeve: sleeve
  card: card
skills:
  insert: {skill: insert, hand: right, object: sleeve, entry: entry, lead_m: 0.28}
truths:
  inside: {mutual: [sleeve, card]}
