# Two prototype2 units (models/prototype2.yaml) on one DC bus, fed by an ideal 560-V source
# through 0.1 ohm: the zonal machine's electric side in its simplest form (the paper's
# Figs 2-3). Zone 2 starts extended and lowers while zone 1 lifts, then lifts while zone 1
# lowers, so each zone's regenerated power drives the other instead of going back to the
# source. docs/models.md gives the figures.
name: two-zones-bus
description: two prototype2 units on one DC bus, one lowering while the other lifts
nodes:
  bus: {domain: dc, capacitance: 2 mF, initial_voltage: 560 V}   # the DC link
components:
  supply: {type: dc_source, port: bus, voltage: 560 V, resistance: 0.1 ohm}
instances:
  z1: {model: prototype2.yaml, connect: {motor.bus: bus}}
  z2:
    model: prototype2.yaml
    connect: {motor.bus: bus}
    set:
      cylinder.initial_position: 310 mm
      scenario.motor_speed: [[0 s, 0 rpm], [1 s, 0 rpm], [1.2 s, -1000 rpm], [5.5 s, -1000 rpm],
                             [5.7 s, 0 rpm], [7 s, 0 rpm], [7.2 s, 1000 rpm], [11.5 s, 1000 rpm],
                             [11.7 s, 0 rpm]]
