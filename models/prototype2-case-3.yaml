# prototype2-case-3.yaml - prototype2 with the pumps' external leakage lines connected as in the seed
# paper's Case III (its Figure 7): the drain of P1 goes to line_b (accumulator B), the drain of P2 to line_a (accumulator A).
# Everything else is prototype2.yaml. The paper's analysis (eqs 14-25) and its simulation
# (Figure 13) reject this case: a drain line on the rod side sees ~0.93-1 MPa, above the
# 0.3 MPa continuous leakage-line limit of the AZMF units.
name: prototype2-case-3
description: prototype2 with leakage Case III (P2 drain to A, P1 drain to B)

fluid:
  density: 870 kg/m3
  bulk_modulus: 1500 MPa
  air_fraction: 0.005
  viscosity: 46 cSt

nodes:
  line_a: {volume: 0.1 L, initial_pressure: 0.38 MPa}   # between the pumps, accumulator A
  line_b: {volume: 0.1 L, initial_pressure: 0.93 MPa}   # rod side, accumulator B
  line_c: {volume: 0.1 L}                               # piston side (initial p from equilibrium)

components:
  motor:                              # IndraDyn T MST130A-0250-N, Table 1
    type: pmsm
    torque_constant: 1.3 Nm/A
    resistance: 5.9 ohm
    inductance: 17.5 mH
    inertia: 2.0e-3 kg.m2             # not in Table 1: typical of this frame size
    max_torque: 13 Nm
    rated_torque: 4.5 Nm
    max_speed: 4000 rpm
    rated_speed: 2500 rpm
    dc_voltage: 560 V
  p1:                                 # AZMF-12-011U, Table 2
    type: pump
    shaft: motor
    displacement: 11 cm3/rev
    a: line_a
    b: line_c
    drain: line_b
    volumetric_efficiency: 0.95       # catalogue class of small gear units, at the point below
    hydromechanical_efficiency: 0.88
    rated_speed: 1500 rpm
    rated_pressure: 10 MPa
    inertia: 1.0e-5 kg.m2
    max_pressure: 25 MPa
    drain_limit: 0.3 MPa
    drain_limit_short: 1 MPa
    min_speed: 500 rpm
    max_speed: 3500 rpm
  p2:                                 # AZMF-12-008U, Table 3
    type: pump
    shaft: motor
    displacement: 8 cm3/rev
    a: line_b
    b: line_a
    drain: line_a
    volumetric_efficiency: 0.95
    hydromechanical_efficiency: 0.88
    rated_speed: 1500 rpm
    rated_pressure: 10 MPa
    inertia: 0.8e-5 kg.m2
    max_pressure: 25 MPa
    drain_limit: 0.3 MPa
    drain_limit_short: 1 MPa
    min_speed: 500 rpm
    max_speed: 3500 rpm
  cylinder:                           # MIRO C-10-60/30x400
    type: cylinder
    piston_diameter: 60 mm
    rod_diameter: 30 mm
    stroke: 400 mm
    initial_position: 20 mm
    cap: line_c
    rod: line_b
    load: payload
  acc_a:                              # Parker AD100B20T9A1, Table 4
    type: accumulator
    port: line_a
    volume: 1 L
    precharge: 0.15 MPa
    polytropic_index: 1.4
  acc_b:
    type: accumulator
    port: line_b
    volume: 1 L
    precharge: 0.36 MPa
    polytropic_index: 1.4
  payload:
    type: mass
    mass: 150 kg

scenario:
  duration: 14 s
  output_interval: 10 ms
  # lift at 1000 rpm, hold, lower at -1000 rpm (the paper's lift-lower cycle)
  motor_speed: [[0 s, 0 rpm], [1 s, 0 rpm], [1.2 s, 1000 rpm], [5.5 s, 1000 rpm], [5.7 s, 0 rpm],
                [7 s, 0 rpm], [7.2 s, -1000 rpm], [11.5 s, -1000 rpm], [11.7 s, 0 rpm]]
