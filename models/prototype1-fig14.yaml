# prototype1-fig14.yaml - prototype1.yaml with its losses calibrated to the seed paper's
# Figure 14, the measured Sankey diagram of the lift at 400 rpm with 150 kg: electrical
# machine losses 20.7 %, hydro-mechanical losses 33.4 %, the rest (45.9 %) lifting the load
# (converter excluded, as in the paper). Two parameters were fitted, one per share, by a
# secant search on `ddh energy`'s lift Sankey: the motor's winding resistance (which sets the
# copper loss, the machine's dominant loss at 400 rpm: 4.0 -> 1.33 ohm line to line) and the
# pumps' hydro-mechanical efficiency (0.95 -> 0.795 at 1500 rpm, 10 MPa; friction and
# leakage are otherwise prototype1's). Result: 20.4 % / 33.4 % / 45.4 % (+0.8 % stored).
# The paper's Figure 5 torque (~7 Nm) and Figure 14 losses pull in opposite directions: with
# these losses the lifting torque is higher than 7 Nm, so prototype1.yaml keeps the lighter
# losses that reproduce Figure 5 and this file the ones that reproduce Figure 14.
name: prototype1-fig14
description: prototype1 with its losses calibrated to the measured Sankey diagram (Fig 14)

fluid:
  density: 870 kg/m3
  bulk_modulus: 1500 MPa
  air_fraction: 0.02
  viscosity: 46 cSt

nodes:
  tank_line: {}                                              # held by the tank
  line_p1: {volume: 0.3 L, wall_bulk_modulus: 300 MPa}       # P1 <-> piston side (initial p from equilibrium)
  line_p2: {volume: 0.3 L, wall_bulk_modulus: 300 MPa, initial_pressure: 0.12 MPa}  # P2 <-> rod side

components:
  motor:                              # Unimotor 115U2C (typical data of the frame)
    type: pmsm
    torque_constant: 1.6 Nm/A
    resistance: 1.33 ohm             # calibrated: electrical machine losses 20.7 %
    inductance: 15 mH
    inertia: 1.0e-3 kg.m2
    max_torque: 15 Nm
    rated_torque: 5.5 Nm
    max_speed: 3000 rpm
    rated_speed: 3000 rpm
    dc_voltage: 560 V
  gearbox:
    type: gearbox
    input: motor
    ratio: 1
    efficiency: 0.97
  p1:                                 # Vivoil XV-2M, 22.8 cm3/rev
    type: pump
    shaft: gearbox
    displacement: 22.8 cm3/rev
    a: tank_line
    b: line_p1
    drain: tank_line
    volumetric_efficiency: 0.97
    hydromechanical_efficiency: 0.795  # calibrated: hydro-mechanical losses 33.4 %
    rated_speed: 1500 rpm
    rated_pressure: 10 MPa
    inertia: 2.0e-5 kg.m2
  p2:                                 # Vivoil XV-2M, 14.4 cm3/rev
    type: pump
    shaft: gearbox
    displacement: 14.4 cm3/rev
    a: line_p2
    b: tank_line
    drain: tank_line
    volumetric_efficiency: 0.83
    hydromechanical_efficiency: 0.795  # calibrated: hydro-mechanical losses 33.4 %
    rated_speed: 1500 rpm
    rated_pressure: 10 MPa
    inertia: 1.5e-5 kg.m2
  cylinder:                           # MIRO C-10-60/30x400 on the test crane
    type: cylinder
    piston_diameter: 60 mm
    rod_diameter: 30 mm
    stroke: 400 mm
    initial_position: 20 mm
    cap: line_p1
    rod: line_p2
    load: crane
  crane:
    type: boom
    boom_mass: 20 kg
    boom_length: 1.5 m
    base_x: 0.1 m
    base_y: -0.6 m
    attach_radius: 0.5 m
    retracted_length: 0.626 m
    tip_load: payload
  payload:
    type: mass
    mass: 150 kg
  tank:
    type: tank
    port: tank_line
    pressure: 0.1 MPa

scenario:
  duration: 14 s
  output_interval: 10 ms
  # Figure 5: lift from 1 s to 7 s, lower from 7 s to 13 s, 400 rpm
  # (the lowering stops a little earlier than the lift: leakage makes it retract faster)
  motor_speed: [[0 s, 0 rpm], [1 s, 0 rpm], [1.2 s, 400 rpm], [6.8 s, 400 rpm], [7 s, 0 rpm],
                [7.2 s, -400 rpm], [12.2 s, -400 rpm], [12.4 s, 0 rpm]]
