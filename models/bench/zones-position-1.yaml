# 1 prototype2-position units (models/prototype2-position.yaml) made by composition, each
# with its own drive and its own profile: the benchmark of how the cost of drives in
# the loop grows with the machine (make bench). Unit i lifts to 300 - 10 (i - 1) mm,
# starting 50 (i - 1) ms later than unit 1.
name: zones-position-1
description: 1 position-controlled prototype2 units, each with its drive
instances:
  z1:
    model: ../prototype2-position.yaml
    set: {scenario.position: [[0 s, 20 mm], [1.00 s, 20 mm], [1.01 s, 300 mm], [7.00 s, 300 mm], [7.01 s, 20 mm]]}
