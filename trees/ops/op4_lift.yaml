# yaml-language-server: $schema=../schemas/op.schema.json
# Op.4 (lift): Move B with A so that B is constrained only by A: lifting.
# After it the camera should show: B moves with A.
format: contact-executive/op/2
extends: bases/alg1.yaml
op: 4
name: lift
summary: "Move B with A so that B is constrained only by A: lifting."
change: "(b△a) ∧ (b△c) ⇒ (b△a) ∧ (B⊘C)"
roles: [A, B, C]
check:
  kind: accompany
  pair: [A, B]
  goal: aligned
attempt:                 # the look before the skill: where B was, to see it move with A
  sequence:
    - recovery: {}
    - look: {}
    - skill: {}
    - check: {}
