# yaml-language-server: $schema=../../schemas/op.schema.json
# What the Alg. 2 operations (Op.7-8) share: Alg. 1's parameters and attempt, Θ0 and η for a bend
# angle [deg], and the step ε normal to the contact surface.
format: contact-executive/op/2
extends: alg1.yaml
algorithm: alg2
parameters:
  theta0: {default: -6.0}
  eta: {default: 0.0}
  epsilon0: {default: 3.0, min: 0.0, max: 90.0, description: "ε0: the first step of Θ normal to the contact surface"}
  epsilon_min: {default: 0.5, min: 0.0, max: 90.0, description: "ε_min: the smallest step"}
  eta_epsilon: {default: 0.5, min: 0.0, max: 1.0, description: "η_ε: the step's shrink per attempt, ε ← max(ε_min, η_ε·ε)"}
  independent_step: {default: 0.0, min: -1.0, max: 1.0, description: "ours, not the paper's: after S = independent (A stubbed against B's edge) Θ ← Θ + independent_step·ε; 0 repeats, as Alg. 2 would"}
