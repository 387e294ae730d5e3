# prototype1.yaml - the seed paper's first DDH prototype (its Figure 4): an open circuit
# with a tank. A Unimotor 115U2C servo motor on a Unidrive SP1406 turns, through a gearbox,
# two Vivoil XV-2M internal gear pump/motors of 22.8 (P1) and 14.4 (P2) cm3/rev (R_Q = 0.63)
# that move the MIRO C-10-60/30x400 cylinder (R_A = 0.75) of the test crane, 150 kg at the tip.
# Reproduces Figure 5 (400 rpm, 150 kg): P1-line pressure ~2 MPa rising towards 4 MPa over
# the lift, P2 line from near atmospheric to ~2.6 MPa, torque ~7 Nm lifting, ~1 Nm lowering.
# Choices the paper leaves open (see docs/models.md):
# - load geometry: a 1.5 m boom on the crane's pivot with the rod pin at 0.5 m; it gives the
#   ~3.8:1 lever that turns 150 kg into the measured ~2 MPa at the start of the lift;
# - gearbox 1:1: the measured 7 Nm equals D1 * 2 MPa / 2 pi, so no reduction is in between;
# - aerated oil (open tank, 2 % air) and hose walls: they set how gradually the P2 line rises;
# - P2's leakage (volumetric efficiency 0.83 at 1500 rpm, 10 MPa): it balances the R_Q < R_A
#   excess flow at ~2.6 MPa; P1 is the tighter unit (0.97) or the excess would be smaller;
# - the motor's electrical data are typical of the 115 frame (not given in the paper).
name: prototype1
description: open DDH with tank, Vivoil 22.8/14.4 cm3/rev, gearbox, test crane, 150 kg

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
    resistance: 4.0 ohm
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
    hydromechanical_efficiency: 0.95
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
    hydromechanical_efficiency: 0.95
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
