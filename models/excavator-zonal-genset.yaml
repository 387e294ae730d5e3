# excavator-zonal-genset.yaml - the zonal excavator (units/excavator-front-ddh.yaml) on a
# diesel genset instead of the battery: a 25-kW diesel at 1800 rpm turning a generator with
# an active rectifier, a droop source around 650 V with a little integral action, a 10-F
# supercapacitor bank on the bus for the peaks and what the lowering boom regenerates, and
# a brake chopper above 700 V. Both machines of `ddh compare` then burn diesel.
name: excavator-zonal-genset
description: the zonal excavator on a diesel genset with a supercapacitor, a 20-s dig cycle
nodes:
  bus: {domain: dc, capacitance: 5 mF, initial_voltage: 650 V}
components:
  diesel:                         # a 25-kW class genset engine (typical data)
    type: engine
    inertia: 0.8 kg.m2
    governed_speed: 1800 rpm
    governor_kp: 5 Nm.s/rad
    governor_ki: 50 Nm/rad
    friction_torque: 6 Nm
    viscous_friction: 0.01 Nm.s/rad
    max_torque: [[800 rpm, 90 Nm], [1400 rpm, 140 Nm], [1800 rpm, 135 Nm], [2400 rpm, 110 Nm]]
    indicated_efficiency: 0.42
  gen:
    type: generator
    shaft: diesel
    bus: bus
    inertia: 0.1 kg.m2
    voltage: 650 V
    max_current: 30 A
    voltage_kp: 1 A/V             # a droop of 1 V per A delivered
    voltage_ki: 0.5 A/(V.s)
    efficiency: 0.93
  sc:
    type: supercapacitor
    port: bus
    capacitance: 10 F
    esr: 0.05 ohm
    initial_voltage: 650 V
    max_voltage: 720 V
  chopper: {type: brake_chopper, port: bus, resistance: 20 ohm, on_voltage: 700 V, band: 10 V}
instances:
  machine:
    model: units/excavator-front-ddh.yaml
    prefix: ""
    connect: {boom_motor.bus: bus, arm_motor.bus: bus, bucket_motor.bus: bus,
              swing_motor.bus: bus}
