# 8 independent prototype2 units (models/prototype2.yaml) made by composition: the
# benchmark of how the solver's cost grows with the machine (make bench).
name: zones-8
description: 8 independent prototype2 units, open loop
instances:
  z1: {model: ../prototype2.yaml}
  z2: {model: ../prototype2.yaml}
  z3: {model: ../prototype2.yaml}
  z4: {model: ../prototype2.yaml}
  z5: {model: ../prototype2.yaml}
  z6: {model: ../prototype2.yaml}
  z7: {model: ../prototype2.yaml}
  z8: {model: ../prototype2.yaml}
