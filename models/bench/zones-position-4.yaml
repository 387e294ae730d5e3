# 4 prototype2-position units (models/prototype2-position.yaml) made by composition, each
# with its own drive and its own profile: the benchmark of how the cost of drives in
# the loop grows with the machine (make bench). Unit i lifts to 300 - 10 (i - 1) mm,
# starting 50 (i - 1) ms later than unit 1.
name: zones-position-4
description: 4 position-controlled prototype2 units, each with its drive
instances:
  z1:
    model: ../prototype2-position.yaml
    set: {scenario.position: [[0 s, 20 mm], [1.00 s, 20 mm], [1.01 s, 300 mm], [7.00 s, 300 mm], [7.01 s, 20 mm]]}
  z2:
    model: ../prototype2-position.yaml
    set: {scenario.position: [[0 s, 20 mm], [1.05 s, 20 mm], [1.06 s, 290 mm], [7.05 s, 290 mm], [7.06 s, 20 mm]]}
  z3:
    model: ../prototype2-position.yaml
    set: {scenario.position: [[0 s, 20 mm], [1.10 s, 20 mm], [1.11 s, 280 mm], [7.10 s, 280 mm], [7.11 s, 20 mm]]}
  z4:
    model: ../prototype2-position.yaml
    set: {scenario.position: [[0 s, 20 mm], [1.15 s, 20 mm], [1.16 s, 270 mm], [7.15 s, 270 mm], [7.16 s, 20 mm]]}
