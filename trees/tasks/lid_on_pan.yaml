# yaml-language-server: $schema=../schemas/task.schema.json
# Put a lid on a pot that stands up to 3 cm from where it should: Op.1, Θ = the aim's standoff
# from the pot's nominal place [m] (x, y); δ from the camera moves the aim onto the pot.
format: contact-executive/task/1
task: lid_on_pan
scene: lid_on_pan
success: lid_seated
max_ticks: 12000
steps:
  - op: cover
    id: cover_pot
    bind: {A: lid, B: pot, C: table}
    skill: place_lid
    delta: {plane_z_m: 0.08, components: [x, y]}
    params: {theta0: [0.0, 0.0], eta: 1.0, delta0_m: 0.005, max_attempts: 5}
