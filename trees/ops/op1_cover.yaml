# yaml-language-server: $schema=../schemas/op.schema.json
# Op.1 (cover): Place A on B so that A is constrained by B: covering, placing.
# After it the camera should show: A over B.
format: contact-executive/op/2
extends: bases/alg1.yaml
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
