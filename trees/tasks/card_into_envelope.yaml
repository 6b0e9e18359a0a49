# yaml-language-server: $schema=../schemas/task.schema.json
# Slide a card into an envelope held in the other hand (Op.7, Alg. 2): Θ is the right wrist's
# bend [deg]; the envelope's skew decides which bend goes in, the camera says which way to go.
format: contact-executive/task/1
task: card_into_envelope
scene: card_envelope
success: card_inside
max_ticks: 12000
steps:
  - op: insert
    id: insert_card
    bind: {A: card, B: envelope}
    skill: slide_in
    params: {theta0: -6.0, eta: 0.0, epsilon0: 3.0, eta_epsilon: 0.5, epsilon_min: 0.5, max_attempts: 6,
             independent_step: 1.0}
