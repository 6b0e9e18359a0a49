# yaml-language-server: $schema=../schemas/task.schema.json
# Put the notebook on the tray (unless it is there already), take it off, and put it back — the
# second time starting from the aim the first placing learnt, so it needs no correction. One
# subtree file (trees/subtrees/place_unless_there.yaml) serves both placings, its ids prefixed
# first/ and again/.
format: contact-executive/task/1
task: notebook_back_on_tray
scene: notebook_tray          # trees/scenes/notebook_tray.yaml
success: notebook_on_tray
max_ticks: 30000
steps:
  - subtree:
      file: place_unless_there
      id: first
      ports: {object: notebook, onto: tray, under: table, place: put_on_tray, plane_z_m: 0.02}
  - op: uncover               # Op.2: the notebook off the tray, set down aside
    id: off_tray
    bind: {A: notebook, B: tray, C: table}
    skill: take_off_tray
    delta: {plane_z_m: 0.02, components: [x, y]}
    params: {theta0: [0.0, 0.0], eta: 0.0, delta0_m: 0.09, max_attempts: 2}   # apart: centres farther than the half-widths
  - subtree:
      file: place_unless_there
      id: again
      ports: {object: notebook, onto: tray, under: table, place: put_on_tray, plane_z_m: 0.02}
      params:
        place: {theta0: {from: first/place}}   # start from the aim the first placing learnt
