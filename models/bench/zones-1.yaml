# 1 independent prototype2 units (models/prototype2.yaml) made by composition: the
# benchmark of how the solver's cost grows with the machine (make bench).
name: zones-1
description: 1 independent prototype2 units, open loop
instances:
  z1: {model: ../prototype2.yaml}
