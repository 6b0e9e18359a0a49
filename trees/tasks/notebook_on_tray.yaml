# yaml-language-server: $schema=../schemas/task.schema.json
# Put a printed notebook on a tray that stands up to 3 cm from where it should (Op.1, Alg. 1):
# Θ is the aim's standoff from the tray's declared place [m] (x, y); δ moves the aim.
format: contact-executive/task/1
task: notebook_on_tray
scene: notebook_tray          # trees/scenes/notebook_tray.yaml
success: notebook_on_tray
max_ticks: 12000
steps:
  - op: cover
    id: on_tray
    bind: {A: notebook, B: tray, C: table}
    skill: put_on_tray
    delta: {plane_z_m: 0.02, components: [x, y]}
    params: {theta0: [0.0, 0.0], eta: 1.0, delta0_m: 0.015, max_attempts: 5}
