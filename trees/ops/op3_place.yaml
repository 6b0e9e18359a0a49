# yaml-language-server: $schema=../schemas/op.schema.json
# Op.3 (place): Move A, which constrains B, so that B is also constrained by C: a part of placing.
# After it the camera should show: B over C.
format: contact-executive/op/2
extends: bases/alg1.yaml
op: 3
name: place
summary: "Move A, which constrains B, so that B is also constrained by C: a part of placing."
change: "(b△a) ∧ (B⊘C) ⇒ (b△a) ∧ (b△c)"
roles: [A, B, C]
check:
  kind: hierarchy
  pair: [B, C]
  expect: one_way_up
  goal: aligned
