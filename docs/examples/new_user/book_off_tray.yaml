# Take the book off the tray and set it aside: Op.2, the check asks for the two apart, |δ| beyond
# 12 cm once its bound is taken off (docs/examples/new_user/book_tray.yaml).
format: contact-executive/task/1
task: book_off_tray
scene: book_tray.yaml
success: book_off
max_ticks: 8000
steps:
  - op: uncover
    bind: {A: book, B: tray, C: table}
    skill: take_book_off
    delta: {plane_z_m: 0.02, components: [x, y]}
    params: {theta0: [0.0, 0.0], eta: 0.0, delta0_m: 0.12, max_attempts: 3}
