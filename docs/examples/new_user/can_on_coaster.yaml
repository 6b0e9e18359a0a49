# The can onto the coaster (Op.1, Alg. 1): Θ is the aim's standoff from the coaster's declared
# place [m]; δ on the coaster's top.
format: contact-executive/task/1
task: can_on_coaster
scene: can_coaster.yaml
success: can_on_coaster
max_ticks: 8000
steps:
  - op: cover
    bind: {A: can, B: coaster, C: table}
    skill: put_can
    delta: {plane_z_m: 0.005, components: [x, y]}
    params: {theta0: [0.0, 0.0], eta: 1.0, delta0_m: 0.015, max_attempts: 4}
