# The tea box onto the coaster (Op.1, Alg. 1): Θ is the aim's standoff from the coaster's declared
# place [m]; δ on the coaster's top.
format: contact-executive/task/1
task: tea_on_coaster
scene: tea_coaster.yaml
success: tea_on_coaster
max_ticks: 9000
steps:
  - op: cover
    bind: {A: tea, B: coaster, C: table}
    skill: put_tea
    delta: {plane_z_m: 0.006, components: [x, y]}
    params: {theta0: [0.0, 0.0], eta: 1.0, delta0_m: 0.012, max_attempts: 4}
