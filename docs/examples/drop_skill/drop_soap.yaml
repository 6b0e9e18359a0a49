format: contact-executive/task/1
task: drop_soap
scene: soap_dish.yaml
success: soap_in_dish
max_ticks: 6000
steps:
  - op: cover
    bind: {A: soap, B: dish, C: table}
    skill: drop_soap
    delta: {plane_z_m: 0.016, components: [x, y]}
    params: {theta0: [0.0, 0.0], delta0_m: 0.03, max_attempts: 1}   # dropped, it cannot be dropped again
