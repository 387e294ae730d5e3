# prototype2-isothermal.yaml - prototype2-thermal.yaml's circuit without its thermal
# network: its oil held at that model's initial 20 degC (an ambient on the node the lines
# name), no heat routed, no temperature a state. `make bench` runs the two in turns to price
# the thermal states (docs/thermal.md, "Cost"); test_components (test_isothermal_twin)
# checks that the two run alike while prototype2-thermal's temperatures stay at 20 degC.
name: prototype2-isothermal
description: prototype2-thermal without its thermal network (oil held at 20 degC)

fluid:
  viscosity: [[40 degC, 46 cSt], [100 degC, 8 cSt]]

instances:
  unit:
    model: ../prototype2.yaml
    prefix: ""
    set: {line_a.thermal: oil, line_b.thermal: oil, line_c.thermal: oil,
          p1.volumetric_efficiency: 1, p2.volumetric_efficiency: 1,
          p1.viscous_friction: 0.0008 Nm.s/rad, p2.viscous_friction: 0.0006 Nm.s/rad}

nodes:
  oil: {domain: thermal}

components:
  oil_held: {type: ambient, port: oil, temperature: 20 degC}
