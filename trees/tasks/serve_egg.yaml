# yaml-language-server: $schema=../schemas/task.schema.json
# Serve a fried egg (paper, Experiment 2): scoop it from the pan, lift it, put it on the dish,
# and pull the spatula out from under it. Run: executive run trees/tasks/serve_egg.yaml
format: contact-executive/task/1
task: serve_egg
scene: egg_spatula
success: egg_on_dish          # ground truth that judges the run (evaluation only)
max_ticks: 30000
steps:
  - group:                    # if the egg falls while lifted or carried, restart from Op.5
      id: serve
      max_attempts: 3
      steps:
        - op: scoop           # Op.5: spatula A under egg B, B on pan C
          id: scoop
          bind: {A: spatula.blade, B: egg, C: pan}
          skill: scoop        # Θ: the blade's aim short of the egg's nominal place [m], along x and y
          recovery: shake_pan # before every retry: the egg slides back towards the centre
          delta: {plane_z_m: 0.004, components: [x, y]}
          # δ0: every lift kept the egg scooped within 28 mm of the blade's centre, 75 of 75
          # (python bench/scoop_tolerance.py); the check wants |δ| + its bound below 27 mm
          params: {theta0: [0.0, 0.0], eta: 1.0, delta0_m: 0.027, max_attempts: 5}
        - op: lift            # Op.4: the egg moves with the spatula
          id: lift
          bind: {A: spatula.blade, B: egg, C: pan}
          skill: lift
          delta: {plane_z_m: 0.004}
          params: {theta0: 0.08, delta0_m: 0.03, max_attempts: 1}
        - op: place           # Op.3: egg B over dish C
          id: place
          bind: {A: spatula.blade, B: egg, C: dish}
          skill: place_on_dish
          delta: {plane_z_m: 0.006, components: [y]}
          # on the dish (radius 10 cm) when the egg's centre is within 8 cm of the dish's
          params: {theta0: 0.0, delta0_m: 0.08, max_attempts: 1}
  - op: withdraw              # Op.6: spatula A and egg B apart
    id: withdraw
    bind: {A: spatula.blade, B: egg, C: dish}
    skill: withdraw
    delta: {plane_z_m: 0.006, components: [x]}
    params: {theta0: 0.12, eta: 0.0, delta0_m: 0.05, max_attempts: 2}
  - check:                    # the spatula gone: is the egg on the dish, its centre surely within 8 cm of the dish's?
      id: on_dish             # (Op.3's check above measures only across the tip, as its Θ moves)
      op: place
      bind: {A: spatula.blade, B: egg, C: dish}
      delta: {plane_z_m: 0.006, components: [x, y]}
      params: {delta0_m: 0.08}
