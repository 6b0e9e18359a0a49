# yaml-language-server: $schema=../schemas/op.schema.json
# Op.6 (withdraw): Set A apart from B so that B is constrained only by C: a part of placing.
# After it the camera should show: A and B apart.
format: contact-executive/op/2
extends: bases/alg1.yaml
op: 6
name: withdraw
summary: "Set A apart from B so that B is constrained only by C: a part of placing."
change: "(b△a) ∧ (b△c) ⇒ (A⊘B) ∧ (b△c)"
roles: [A, B, C]
check:
  kind: hierarchy
  pair: [A, B]
  expect: independent
  goal: apart
