# yaml-language-server: $schema=../schemas/op.schema.json
# Op.5 (scoop): Catch B with A so that B is constrained by A: scooping, pressing.
# After it the camera should show: A under B.
format: contact-executive/op/2
extends: bases/alg1.yaml
op: 5
name: scoop
summary: "Catch B with A so that B is constrained by A: scooping, pressing."
change: "(A⊘B) ∧ (b△c) ⇒ (b△a) ∧ (b△c)"
roles: [A, B, C]
check:
  kind: hierarchy
  pair: [A, B]
  expect: one_way_down
  goal: aligned
