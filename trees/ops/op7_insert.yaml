# yaml-language-server: $schema=../schemas/op.schema.json
# Op.7 (insert): Make A and B touch on two surfaces, A going into B: inserting, cutting.
# After it the camera should show: mutual.
format: contact-executive/op/2
extends: bases/alg2.yaml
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
