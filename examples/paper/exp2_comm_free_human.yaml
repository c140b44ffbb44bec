# The paper's second experiment (section VI-A, communication-free): the same two tasks,
# no messages between the robots, and a person walking through the arena. Each robot
# runs the model predictive controller of eq. (3) whenever it senses a robot or the
# person inside its 0.8 m sensing disc, and the nominal controller otherwise. The robots
# start at opposite corners so that their routes cross in the upper half.
name: exp2_comm_free_human
description: "2 robots + a walking person, communication-free MPC, 120 s (paper section VI-A)"
workspace:
  grid: {rows: 5, cols: 6, cell_m: 1.0}
robots:
  - name: rosie0
    start: {x_m: 5.5, y_m: 0.5, theta_rad: 3.14159}
    task: "[]<> R8 && []<> R20"
    footprint_radius_m: 0.2
  - name: rosie1
    start: {x_m: 0.5, y_m: 3.5, theta_rad: 0.0}
    task: "[]<> R17 && []<> R21"
    footprint_radius_m: 0.2
people:
  - name: walker
    radius_m: 0.25
    motion:
      kind: goal-seeking
      start: [3.5, 0.4]
      goals: [[1.5, 2.6], [4.4, 3.4], [2.6, 0.6], [0.6, 4.4], [5.4, 2.5], [3.5, 0.4]]
      speed_mps: 0.3
      loop: true
      start_s: 5.0
strategy: comm-free
# The shield's speed assumption on others (docs/shield.md, A1), from this scenario: the
# walker walks at 0.3 m/s, the robots drive at 0.35 m/s at most.
shield: {others_speed_max_mps: 0.5}
duration_s: 120
dt_s: 0.1
seed: 2
