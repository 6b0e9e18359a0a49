# The paper's Experiment 1 (Op.7, Alg. 2): put a file into a folder held in the other hand. Both
# hands hold their objects flat under the head camera; the right hand bends its wrist by Θ and
# slides the file +y into the folder's opening. Each set-up's folder is skewed — its entry edge
# off its declared height, twisted in the hand, sprung open more or less — so the bend that goes
# in differs per folder: too high rides over the front sheet, too low catches under the lip.
# The plastic file bends when its edge is blocked, so an edge that meets the lip's fold slides on.
format: contact-executive/scene/1
scene: file_folder
description: put a file into a folder held in the other hand (Op.7)
physics: {physics_rate_hz: 480, control_rate_hz: 120, solver_iterations: 40}
draws:
  edge_offset: {uniform: [-0.012, 0.012]}   # the folder's entry edge height off nominal [m]
  gap: {uniform: [0.002, 0.010]}            # how far the folder is sprung open [m]
  twist: {uniform: [-3.0, 3.0]}             # its roll in the hand about the entry axis [deg]
  grip_jitter: {uniform: {low: [-0.002, -0.002], high: [0.002, 0.002]}}   # the file in its hand [m]
arms:
  left: {mount_m: [0.05, 0.65], yaw_deg: -74.48451336700703, grip_force_n: 30}
  right: {mount_m: [0.05, -0.7], yaw_deg: 74.48451336700703, grip_force_n: 8}
objects:
  folder:
    part: folder
    width_m: 0.24
    length_m: 0.30
    gap_m: $gap
    pose: {position_m: [0.28, -0.02, 0.16], offset_m: [0, 0, $edge_offset], rpy_deg: [$twist, 0, 0]}
    held: {hand: left, position_m: [0, 0.28, 0], rpy_deg: [90, 0, 0]}    # pinched across, from +y
  file:
    part: bending_sheet
    half_extents_m: [0.09, 0.13, 0.0005]
    rgba: [0.85, 0.12, 0.1, 1.0]
    pose: {position_m: [0.28, -0.20, 0.18]}
    held: {hand: right, position_m: [0, -0.11, 0], rpy_deg: [90, 0, 180], offset_m: $grip_jitter}   # from -y
regions:
  file: file
  folder: folder
skills:
  insert: {skill: insert, hand: right, object: file, entry: folder, lead_m: 0.24}
truths:
  inside: {mutual: [file, folder]}
