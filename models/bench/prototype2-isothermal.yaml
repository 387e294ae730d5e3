# prototype2-isothermal.yaml - prototype2-thermal.yaml's circuit without its thermal
# network: the same fluid and the same ideal pumps with viscous friction, their coefficients
# as given (at the fluid's temperature) throughout. `make bench` runs it beside
# prototype2-thermal to price the thermal states (docs/thermal.md, "Cost").
name: prototype2-isothermal
description: prototype2-thermal without its thermal network, for the thermal states' cost

fluid:
  viscosity: [[40 degC, 46 cSt], [100 degC, 8 cSt]]

instances:
  unit:
    model: ../prototype2.yaml
    prefix: ""
    set: {p1.volumetric_efficiency: 1, p2.volumetric_efficiency: 1,
          p1.viscous_friction: 0.0008 Nm.s/rad, p2.viscous_friction: 0.0006 Nm.s/rad}
