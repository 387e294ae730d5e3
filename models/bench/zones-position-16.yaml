# 16 prototype2-position units (models/prototype2-position.yaml) made by composition, each
# with its own drive and its own profile: the benchmark of how the cost of drives in
# the loop grows with the machine (make bench). Unit i lifts to 300 - 10 (i - 1) mm,
# starting 50 (i - 1) ms later than unit 1.
name: zones-position-16
description: 16 position-controlled prototype2 units, each with its drive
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
  z5:
    model: ../prototype2-position.yaml
    set: {scenario.position: [[0 s, 20 mm], [1.20 s, 20 mm], [1.21 s, 260 mm], [7.20 s, 260 mm], [7.21 s, 20 mm]]}
  z6:
    model: ../prototype2-position.yaml
    set: {scenario.position: [[0 s, 20 mm], [1.25 s, 20 mm], [1.26 s, 250 mm], [7.25 s, 250 mm], [7.26 s, 20 mm]]}
  z7:
    model: ../prototype2-position.yaml
    set: {scenario.position: [[0 s, 20 mm], [1.30 s, 20 mm], [1.31 s, 240 mm], [7.30 s, 240 mm], [7.31 s, 20 mm]]}
  z8:
    model: ../prototype2-position.yaml
    set: {scenario.position: [[0 s, 20 mm], [1.35 s, 20 mm], [1.36 s, 230 mm], [7.35 s, 230 mm], [7.36 s, 20 mm]]}
  z9:
    model: ../prototype2-position.yaml
    set: {scenario.position: [[0 s, 20 mm], [1.40 s, 20 mm], [1.41 s, 220 mm], [7.40 s, 220 mm], [7.41 s, 20 mm]]}
  z10:
    model: ../prototype2-position.yaml
    set: {scenario.position: [[0 s, 20 mm], [1.45 s, 20 mm], [1.46 s, 210 mm], [7.45 s, 210 mm], [7.46 s, 20 mm]]}
  z11:
    model: ../prototype2-position.yaml
    set: {scenario.position: [[0 s, 20 mm], [1.50 s, 20 mm], [1.51 s, 200 mm], [7.50 s, 200 mm], [7.51 s, 20 mm]]}
  z12:
    model: ../prototype2-position.yaml
    set: {scenario.position: [[0 s, 20 mm], [1.55 s, 20 mm], [1.56 s, 190 mm], [7.55 s, 190 mm], [7.56 s, 20 mm]]}
  z13:
    model: ../prototype2-position.yaml
    set: {scenario.position: [[0 s, 20 mm], [1.60 s, 20 mm], [1.61 s, 180 mm], [7.60 s, 180 mm], [7.61 s, 20 mm]]}
  z14:
    model: ../prototype2-position.yaml
    set: {scenario.position: [[0 s, 20 mm], [1.65 s, 20 mm], [1.66 s, 170 mm], [7.65 s, 170 mm], [7.66 s, 20 mm]]}
  z15:
    model: ../prototype2-position.yaml
    set: {scenario.position: [[0 s, 20 mm], [1.70 s, 20 mm], [1.71 s, 160 mm], [7.70 s, 160 mm], [7.71 s, 20 mm]]}
  z16:
    model: ../prototype2-position.yaml
    set: {scenario.position: [[0 s, 20 mm], [1.75 s, 20 mm], [1.76 s, 150 mm], [7.75 s, 150 mm], [7.76 s, 20 mm]]}
