# yaml-language-server: $schema=../schemas/task.schema.json
# Slide a sleeve over a card held in the other hand: Op.8 with Alg. 2, Θ the wrist's bend [deg].
format: contact-executive/task/1
task: sleeve_over_card
scene: sleeve_card
success: inside
max_ticks: 12000
steps:
  - op: envelop
    id: envelop_card
    bind: {A: sleeve, B: card}
    skill: insert
    params: {theta0: -6.0, eta: 0.0, epsilon0: 3.0, eta_epsilon: 0.5, epsilon_min: 0.5, max_attempts: 6,
             independent_step: 1.0}   # a stub at the lip's edge: lift the edge
