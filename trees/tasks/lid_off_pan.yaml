# yaml-language-server: $schema=../schemas/task.schema.json
# Take a lid off a pot and set it down beside it: Op.2. A heavy lid can pull out of the grip;
# the recovery grips harder before the operation is redone.
format: contact-executive/task/1
task: lid_off_pan
scene: lid_off_pan
success: lid_off
max_ticks: 12000
steps:
  - op: uncover
    id: uncover_pot
    bind: {A: lid, B: pot, C: table}
    skill: take_lid_off
    recovery: grip_harder
    delta: {plane_z_m: 0.08, components: [x, y]}
    params: {theta0: [0.0, 0.0], eta: 0.0, delta0_m: 0.15, max_attempts: 3}
