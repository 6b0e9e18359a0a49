# yaml-language-server: $schema=../schemas/op.schema.json
# Op.7 (insert): Make A and B touch on two surfaces, A going into B: inserting, cutting.
# After it the camera should show: mutual.
format: contact-executive/op/1
op: 7
name: insert
summary: "Make A and B touch on two surfaces, A going into B: inserting, cutting."
change: "(A⊘B) ⇒ (ai△bi) ∧ (aj△bj)"
roles: [A, B]
check:
  kind: hierarchy
  pair: [A, B]
  expect: mutual
  goal: aligned
algorithm: alg2
parameters:
  theta0: {default: -6.0, vector: true, description: "Θ0: the skill's policy parameter (its unit is the skill's); a list when δ has several components"}
  eta: {default: 0.0, min: 0.0, max: 10.0, description: "η: how much of δ [m] each miss takes off Θ"}
  delta0_m: {default: 0.015, min: 0.0, max: 1.0, description: "δ0: the misalignment [m] below which the pair counts as aligned (above which, apart)"}
  max_attempts: {default: 5, min: 1, max: 50, integer: true, description: "attempts before the operation fails (the paper's loops are unbounded)"}
  timeout_s: {default: 120.0, min: 1.0, max: 3600.0, description: "simulated seconds before the operation fails"}
  epsilon0: {default: 3.0, min: 0.0, max: 90.0, description: "ε0: the first step of Θ normal to the contact surface"}
  epsilon_min: {default: 0.5, min: 0.0, max: 90.0, description: "ε_min: the smallest step"}
  eta_epsilon: {default: 0.5, min: 0.0, max: 1.0, description: "η_ε: the step's shrink per attempt, ε ← max(ε_min, η_ε·ε)"}
  independent_step: {default: 0.0, min: -1.0, max: 1.0, description: "ours, not the paper's: after S = independent (A stubbed against B's edge) Θ ← Θ + independent_step·ε; 0 repeats, as Alg. 2 would"}
tree:
  alg2:
    child:
      sequence:
        - recovery: {}
        - skill: {}
        - check: {}
