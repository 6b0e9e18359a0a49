# yaml-language-server: $schema=../../schemas/op.schema.json
# What the Alg. 1 operations (Op.1-6) share: the policy loop's parameters and the attempt it
# repeats — the recovery (before every attempt but the first), the skill with Θ, the check.
format: contact-executive/op/2
algorithm: alg1
parameters:
  theta0: {default: 0.0, vector: true, description: "Θ0: the skill's policy parameter (its unit is the skill's); a list when δ has several components"}
  eta: {default: 1.0, min: 0.0, max: 10.0, description: "η: how much of δ [m] each miss takes off Θ"}
  delta0_m: {default: 0.015, min: 0.0, max: 1.0, description: "δ0: the misalignment [m] below which the pair counts as aligned (above which, apart)"}
  max_attempts: {default: 5, min: 1, max: 50, integer: true, description: "attempts before the operation fails (the paper's loops are unbounded)"}
  timeout_s: {default: 120.0, min: 1.0, max: 3600.0, description: "simulated seconds before the operation fails"}
attempt:
  sequence:
    - recovery: {}
    - skill: {}
    - check: {}
