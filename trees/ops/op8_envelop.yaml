# yaml-language-server: $schema=../schemas/op.schema.json
# Op.8 (envelop): Make A and B touch on two surfaces, A going around B: covering, clipping.
# After it the camera should show: mutual.
format: contact-executive/op/2
extends: bases/alg2.yaml
op: 8
name: envelop
summary: "Make A and B touch on two surfaces, A going around B: covering, clipping."
change: "(A⊘B) ⇒ (bi△ai) ∧ (bj△aj)"
roles: [A, B]
check:
  kind: hierarchy
  pair: [A, B]
  expect: mutual
  goal: aligned
