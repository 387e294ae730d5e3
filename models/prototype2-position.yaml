# prototype2-position.yaml - prototype2 under the drive's position control (the paper's
# "the program for the electric drive controls both the electrical and hydraulic sides").
# The plant is prototype2.yaml's, plus a load-holding valve at the cylinder's cap port
# (node cap), which the drive closes in its safe state: a valveless DDH pump does not
# hold a load by itself, and a normally closed balance valve across P1 (bv), with which
# the drive pumps the oil that leakage moves into line A (the Case I leakage line) back
# to line B after a homing, so line A stays below the pumps' 0.3 MPa limit cycle after
# cycle. The drive program is ctrl/ (docs/controller.md), run at 1 kHz (position) and
# 4 kHz (speed) with modelled sensors; the converter's current loop at 16 kHz. Scenario:
# lift 20 -> 300 mm and lower again, like the paper's cycle (add scenario.homing to home
# and balance).
#
# prototype2.yaml is the seed paper's second DDH prototype (its Figure 6): a closed,
# tankless circuit. One IndraDyn T MST130A torque motor (Table 1) turns two Bosch Rexroth
# AZMF-12 external gear pump/motors of 11 and 8 cm3/rev (Tables 2 and 3, R_Q = 0.727) on
# one shaft; they move a MIRO C-10-60/30x400 cylinder (R_A = 0.75) lifting 150 kg.
# Accumulator A sits between the pumps (the "tank" line), accumulator B on the rod side
# compensates R_Q != R_A (Table 4: 1 L each). Both external leakage lines go to line A:
# the paper's Case I, the only one that meets the 0.3 MPa leakage-line limit.
# Reproduces: Figure 13 (pressures over a lift/lower cycle) with the paper's simulation
# assumptions set by overrides (see README), and Figure 12 with prototype2-acc-a-only.yaml.
name: prototype2-position
description: prototype2 under the drive's position control, with a load-holding valve

fluid:
  density: 870 kg/m3
  bulk_modulus: 1500 MPa
  air_fraction: 0.005
  viscosity: 46 cSt

nodes:
  line_a: {volume: 0.1 L, initial_pressure: 0.38 MPa}   # between the pumps, accumulator A
  line_b: {volume: 0.1 L, initial_pressure: 0.93 MPa}   # rod side, accumulator B
  line_c: {volume: 0.1 L}                               # piston side, pump to holding valve
  cap: {volume: 0.02 L}                                 # cylinder cap port (both from equilibrium)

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
    current_sample_time: 62.5 us      # the converter's current loop at 16 kHz, as IndraDrive's
  p1:                                 # AZMF-12-011U, Table 2
    type: pump
    shaft: motor
    displacement: 11 cm3/rev
    a: line_a
    b: line_c
    drain: line_a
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
    cap: cap
    rod: line_b
    load: payload
  lhv:                                # load-holding valve (solenoid poppet, normally closed)
    type: holding_valve
    a: line_c
    b: cap
    diameter: 8 mm
    response_time: 20 ms
  bv:                                 # balance valve across P1 (solenoid poppet, normally
    type: holding_valve               # closed): opened by the drive at the retracted stop
    a: line_c                         # to pump leaked-in oil from line A back to line B
    b: line_a
    diameter: 6 mm
    response_time: 20 ms
    default_command: 0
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

controller:
  balance_valve: bv                   # balance after each homing (docs/controller.md)
  balance_speed: 1000 rpm
  feedback: wire                      # the prototype's wire encoder; sensorless is also run
  max_velocity: 60 mm/s               # about the paper's 1000 rpm
  max_acceleration: 0.5 m/s2

scenario:
  duration: 14 s
  output_interval: 10 ms
  # lift 20 -> 300 mm, hold, lower again (the profile generator shapes the steps)
  position: [[0 s, 20 mm], [1 s, 20 mm], [1.001 s, 300 mm], [7 s, 300 mm], [7.001 s, 20 mm]]
