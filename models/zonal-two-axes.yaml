# zonal-two-axes.yaml - the zonal machine of the seed paper's Figs 2-3 in its smallest form:
# two DDH units (models/prototype2-position.yaml, each with its drive program in the loop)
# on one DC bus that a battery feeds. The arm starts extended and lowers while the boom
# lifts, then lifts while the boom lowers, so each unit's regenerated power drives the
# other instead of charging the battery. The battery: a 10-A h lithium-ion pack of about
# 150 cells in series (a 3.6-V NMC cell's open-circuit voltage curve, scaled), with the
# series resistance and RC pair of such a pack. docs/models.md gives the figures.
name: zonal-two-axes
description: two prototype2 units with their drives on one battery bus, one lowering while the other lifts
nodes:
  bus: {domain: dc, capacitance: 2 mF, initial_voltage: 583.3 V}   # the DC link
components:
  pack:
    type: battery
    port: bus
    capacity: 10 A.h
    open_circuit_voltage: [[0 %, 500 V], [10 %, 540 V], [20 %, 553 V], [50 %, 570 V],
                           [80 %, 590 V], [100 %, 615 V]]
    series_resistance: 0.15 ohm
    rc_resistance: 0.1 ohm
    rc_capacitance: 500 F
    initial_soc: 70 %
    max_discharge_current: 30 A
    max_charge_current: 10 A
    min_soc: 10 %
    max_soc: 95 %
instances:
  boom: {model: prototype2-position.yaml, connect: {motor.bus: bus}}
  arm:
    model: prototype2-position.yaml
    connect: {motor.bus: bus}
    set:
      cylinder.initial_position: 300 mm
      line_a.initial_pressure: 0.2377 MPa      # the boom's lines when it holds extended
      line_b.initial_pressure: 0.9475 MPa
      scenario.position: [[0 s, 300 mm], [1 s, 300 mm], [1.001 s, 20 mm], [7 s, 20 mm],
                          [7.001 s, 300 mm]]
