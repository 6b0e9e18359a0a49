# yaml-language-server: $schema=../schemas/subtree.schema.json
# Put an object on a place (Op.1, Alg. 1) unless the camera already sees it there. Θ: the aim's
# standoff from the place's declared position [m] along x and y, which δ moves after a miss.
format: contact-executive/subtree/1
subtree: place_unless_there
summary: put an object on a place (Op.1), unless the camera already sees it there
ports:
  object: the region put on the place (role A)
  onto: the region it goes on (role B)
  under: what the place stands on (role C)
  place: the scene's skill that puts it there (Θ, 2 values, the aim's standoff [m])
  plane_z_m: the height of the plane δ is measured on [m, world]
steps:
  - fallback:
      id: placed
      steps:
        - check:
            id: there_already
            op: cover
            bind: {A: $object, B: $onto, C: $under}
            delta: {plane_z_m: $plane_z_m, components: [x, y]}
            params: {delta0_m: 0.015}
        - op: cover
          id: place
          bind: {A: $object, B: $onto, C: $under}
          skill: $place
          delta: {plane_z_m: $plane_z_m, components: [x, y]}
          params: {theta0: [0.0, 0.0], eta: 1.0, delta0_m: 0.015, max_attempts: 5}
