# zonal-two-axes-genset.yaml - models/zonal-two-axes.yaml with a small diesel genset and a
# supercapacitor on the bus instead of the battery: the hybrid machine without a battery.
# The genset (a 7.5-kW diesel at 1800 rpm turning a generator with an active rectifier) is
# a droop source around 600 V: its voltage loop has almost no integral action, so the bus
# swings with the load and the 5-F supercapacitor bank on it takes the peaks and the
# regenerated energy. A brake chopper above 640 V guards the bus. docs/models.md gives
# the figures.
name: zonal-two-axes-genset
description: two prototype2 units with their drives on a genset bus with a supercapacitor
nodes:
  bus: {domain: dc, capacitance: 2 mF, initial_voltage: 600 V}
components:
  diesel:
    type: engine
    inertia: 0.4 kg.m2
    governed_speed: 1800 rpm
    governor_kp: 2 Nm.s/rad
    governor_ki: 20 Nm/rad
    friction_torque: 3 Nm
    viscous_friction: 0.005 Nm.s/rad
    max_torque: [[800 rpm, 25 Nm], [1400 rpm, 42 Nm], [1800 rpm, 40 Nm], [2400 rpm, 32 Nm]]
    indicated_efficiency: 0.42
  gen:
    type: generator
    shaft: diesel
    bus: bus
    inertia: 0.05 kg.m2
    voltage: 600 V
    max_current: 15 A
    voltage_kp: 1 A/V                  # a droop of 1 V per A delivered
    voltage_ki: 0.5 A/(V.s)
    efficiency: 0.93
  sc:
    type: supercapacitor
    port: bus
    capacitance: 5 F
    esr: 0.1 ohm
    initial_voltage: 600 V
    max_voltage: 650 V
  chopper: {type: brake_chopper, port: bus, resistance: 20 ohm, on_voltage: 640 V, band: 10 V}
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
