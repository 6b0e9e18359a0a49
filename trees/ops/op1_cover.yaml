# yaml-language-server: $schema=../schemas/op.schema.json
# Op.1 (cover): Place A on B so that A is constrained by B: covering, placing.
# After it the camera should show: A over B.
format: contact-executive/op/1
op: 1
name: cover
summary: "Place A on B so that A is constrained by B: covering, placing."
change: "(A⊘B) ∧ (b△c) ⇒ (a△b) ∧ (b△c)"
roles: [A, B, C]
check:
  kind: hierarchy
  pair: [A, B]
  expect: one_way_up
  goal: aligned
algorithm: alg1
parameters:
  theta0: {default: 0.0, vector: true, description: "Θ0: the skill's policy parameter (its unit is the skill's); a list when δ has several components"}
  eta: {default: 1.0, min: 0.0, max: 10.0, description: "η: how much of δ [m] each miss takes off Θ"}
  delta0_m: {default: 0.015, min: 0.0, max: 1.0, description: "δ0: the misalignment [m] below which the pair counts as aligned (above which, apart)"}
  max_attempts: {default: 5, min: 1, max: 50, integer: true, description: "attempts before the operation fails (the paper's loops are unbounded)"}
  timeout_s: {default: 120.0, min: 1.0, max: 3600.0, description: "simulated seconds before the operation fails"}
tree:
  alg1:
    child:
      sequence:
        - recovery: {}
        - skill: {}
        - check: {}
