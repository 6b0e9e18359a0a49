# yaml-language-server: $schema=../schemas/op.schema.json
# Op.2 (uncover): Take A away from B, which constrained it: taking away.
# After it the camera should show: A and B apart.
format: contact-executive/op/2
extends: bases/alg1.yaml
op: 2
name: uncover
summary: "Take A away from B, which constrained it: taking away."
change: "(a△b) ∧ (b△c) ⇒ (A⊘B) ∧ (b△c)"
roles: [A, B, C]
check:
  kind: hierarchy
  pair: [A, B]
  expect: independent
  goal: apart
