# 6x6 grid, one robot patrolling 30 cells and avoiding R31 (issue 13's symbolic-alphabet target).
name: patrol30
workspace:
  grid: {rows: 6, cols: 6, cell_m: 1.0}
robots:
  - name: rosie0
    start: {x_m: 0.5, y_m: 0.5}
    task: "[]<> R1 && []<> R2 && []<> R3 && []<> R4 && []<> R5 && []<> R6 && []<> R7 && []<> R8 && []<> R9 && []<> R10 && []<> R11 && []<> R12 && []<> R13 && []<> R14 && []<> R15 && []<> R16 && []<> R17 && []<> R18 && []<> R19 && []<> R20 && []<> R21 && []<> R22 && []<> R23 && []<> R24 && []<> R25 && []<> R26 && []<> R27 && []<> R28 && []<> R29 && []<> R30 && [] !R31"
