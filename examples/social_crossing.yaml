# Social-force pedestrians: people who steer around robots, each other and the shelves.
name: social-crossing
description: Two robots patrol the ends of a hall that four people cross both ways.
workspace:
  grid: {rows: 4, cols: 10, cell_m: 1.0}
  obstacles: [R15, R16]           # a shelf in the middle of the hall
robots:
  - name: rosie0
    start: {x_m: 0.5, y_m: 0.5}
    task: "[]<> R31 && []<> R10"
  - name: rosie1
    start: {x_m: 9.5, y_m: 3.5, theta_rad: 3.1416}
    task: "[]<> R1 && []<> R40"
people:
  - name: ann                      # back and forth along the hall, at a brisk pace
    motion: {kind: social, start: [2.5, 2.5], goals: [[8.5, 2.5], [1.5, 2.5]], speed_mps: 0.6}
  - name: bob                      # the other way, on the same line
    motion: {kind: social, start: [8.5, 2.5], goals: [[1.5, 2.5], [8.5, 2.5]], speed_mps: 0.5}
  - name: cat                      # goals drawn in free space from her own seed
    motion: {kind: social, start: [4.5, 3.5], speed_mps: 0.4, seed: 7}
  - name: dan                      # keeps a wider berth from robots
    motion: {kind: social, start: [6.5, 0.5], speed_mps: 0.5, robot_strength_mps2: 5.0,
             robot_range_m: 0.6}
strategy: local-comm
connectivity: 8
duration_s: 240
