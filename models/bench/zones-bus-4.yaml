# 4 prototype2 units (models/prototype2.yaml) on one DC bus from an ideal 560-V source: the
# bus couples every zone into one block of the Newton matrix, which KLU factors above 20
# states (make bench).
name: zones-bus-4
description: 4 prototype2 units on one DC bus
nodes:
  bus: {domain: dc, capacitance: 2 mF, initial_voltage: 560 V}
components:
  supply: {type: dc_source, port: bus, voltage: 560 V, resistance: 0.1 ohm}
instances:
  z1: {model: ../prototype2.yaml, connect: {motor.bus: bus}}
  z2: {model: ../prototype2.yaml, connect: {motor.bus: bus}}
  z3: {model: ../prototype2.yaml, connect: {motor.bus: bus}}
  z4: {model: ../prototype2.yaml, connect: {motor.bus: bus}}
