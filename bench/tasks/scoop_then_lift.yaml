# yaml-language-server: $schema=../../trees/schemas/task.schema.json
# bench/scoop_tolerance.py's task: scoop until the egg is on the blade (any |δ|), then lift. How
# far off the blade's centre the egg may lie for the lift to keep it is what the bench measures.
format: contact-executive/task/1
task: scoop_then_lift
scene: egg_spatula
success: egg_on_spatula
max_ticks: 12000
steps:
  - op: scoop
    id: scoop
    bind: {A: spatula.blade, B: egg, C: pan}
    skill: scoop
    recovery: shake_pan
    delta: {plane_z_m: 0.004, components: [x, y]}
    params: {theta0: [0.0, 0.0], eta: 1.0, delta0_m: 0.2, max_attempts: 3}
  - op: lift
    id: lift
    bind: {A: spatula.blade, B: egg, C: pan}
    skill: lift
    delta: {plane_z_m: 0.004}
    params: {theta0: 0.08, delta0_m: 0.03, max_attempts: 1}
