# The puck onto the plate (Op.1, Alg. 1): Θ is the aim's standoff from the plate's declared place
# [m]; δ on the plate's top.
format: contact-executive/task/1
task: puck_on_plate
scene: puck_plate.yaml
success: puck_on_plate
max_ticks: 8000
steps:
  - op: cover
    bind: {A: puck, B: plate, C: table}
    skill: put_puck
    delta: {plane_z_m: 0.006, components: [x, y]}
    params: {theta0: [0.0, 0.0], eta: 1.0, delta0_m: 0.015, max_attempts: 4}
