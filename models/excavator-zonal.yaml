# excavator-zonal.yaml - a zonal excavator (issue 16): the three DDH units and the front of
# units/excavator-front-ddh.yaml (OpenHydraulics' Excavator front, one DDH unit with its
# drive program per cylinder, a 20-s dig cycle) on one DC bus that a battery feeds, so that
# what a lowering boom regenerates drives the other units or goes back into the battery.
# excavator-zonal-genset.yaml puts the same machine on a diesel genset,
# excavator-zonal-levelling.yaml levels with it. docs/models.md says where every number
# comes from, and what the runs give.
name: excavator-zonal
description: the OpenHydraulics excavator's front, one DDH unit per cylinder on a battery bus, a 20-s dig cycle
nodes:
  bus: {domain: dc, capacitance: 5 mF, initial_voltage: 650 V}
components:
  pack:                           # a 650-V lithium-ion pack of 40 A h
    type: battery
    port: bus
    capacity: 40 A.h
    open_circuit_voltage: [[0 %, 560 V], [10 %, 605 V], [20 %, 620 V], [50 %, 640 V],
                           [80 %, 662 V], [100 %, 690 V]]
    series_resistance: 0.05 ohm
    rc_resistance: 0.03 ohm
    rc_capacitance: 2000 F
    initial_soc: 70 %
    max_discharge_current: 150 A
    max_charge_current: 60 A
    min_soc: 10 %
    max_soc: 95 %
instances:
  machine:
    model: units/excavator-front-ddh.yaml
    prefix: ""
    connect: {boom_motor.bus: bus, arm_motor.bus: bus, bucket_motor.bus: bus,
              swing_motor.bus: bus}
