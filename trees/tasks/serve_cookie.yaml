# yaml-language-server: $schema=../schemas/task.schema.json
# Serve a cookie from a baking pan onto a plate with a turner: scoop, lift, place, withdraw, as
# serve_egg does for the egg, on a new scene (trees/scenes/cookie_plate.yaml).
format: contact-executive/task/1
task: serve_cookie
scene: cookie_plate
success: cookie_on_plate
max_ticks: 30000
steps:
  - group:                    # if the cookie falls while lifted or carried, restart from the scoop
      id: serve
      max_attempts: 3
      steps:
        - op: scoop
          id: scoop
          bind: {A: turner.blade, B: cookie, C: pan}
          skill: scoop
          recovery: shake_pan
          delta: {plane_z_m: 0.004, components: [x, y]}
          # the cookie (radius ~3.3 cm) rests on the 8 cm blade as long as its centre is within ~3.5 cm
          params: {theta0: [0.0, 0.0], eta: 1.0, delta0_m: 0.035, max_attempts: 5}
        - op: lift
          id: lift
          bind: {A: turner.blade, B: cookie, C: pan}
          skill: lift
          delta: {plane_z_m: 0.004}
          params: {theta0: 0.08, delta0_m: 0.03, max_attempts: 1}
        - op: place
          id: place
          bind: {A: turner.blade, B: cookie, C: plate}
          skill: put_on_plate
          delta: {plane_z_m: 0.006, components: [y]}
          params: {theta0: 0.0, delta0_m: 0.07, max_attempts: 1}
  - op: withdraw
    id: withdraw
    bind: {A: turner.blade, B: cookie, C: plate}
    skill: withdraw
    delta: {plane_z_m: 0.006, components: [x]}
    params: {theta0: 0.12, eta: 0.0, delta0_m: 0.05, max_attempts: 2}
  - check:                    # the turner gone: is the cookie on the plate, its centre surely within 6 cm of the plate's?
      id: on_plate            # (the 9 cm plate; Op.3's check above measures only across the tip, as its Θ moves)
      op: place
      bind: {A: turner.blade, B: cookie, C: plate}
      delta: {plane_z_m: 0.006, components: [x, y]}
      params: {delta0_m: 0.06}
