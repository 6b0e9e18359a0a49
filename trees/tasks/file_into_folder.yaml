# yaml-language-server: $schema=../schemas/task.schema.json
# Put a file into a folder (paper, Experiment 1): Op.7 with Alg. 2. Θ is the right wrist's
# bend [deg]; the folder's skew decides which bend works, the camera says which way to go.
format: contact-executive/task/1
task: file_into_folder
scene: file_folder
success: inside
max_ticks: 12000
steps:
  - op: insert
    id: insert_file
    bind: {A: file, B: folder}
    skill: insert
    params: {theta0: -6.0, eta: 0.0, epsilon0: 3.0, eta_epsilon: 0.5, epsilon_min: 0.5, max_attempts: 6,
             independent_step: 1.0}   # a stub at the lip's edge: lift the edge
