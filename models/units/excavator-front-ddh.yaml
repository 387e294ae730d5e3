# units/excavator-front-ddh.yaml - the zonal excavator's mechanics and hydraulics, for the
# machines that instance it (excavator-zonal.yaml on a battery, excavator-zonal-genset.yaml
# on a diesel genset): the front (boom, arm, bucket on its four-bar linkage) of the
# OpenHydraulics Modelica library's Excavator example, each cylinder moved by its own DDH
# unit as the seed paper's second prototype is (a servo motor turning two gear pump/motors
# on one shaft, accumulator A between them, accumulator B on the rod side, leakage Case I,
# a load-holding valve at the cap port), with its drive program in the loop
# (docs/controller.md), and the 20-s dig cycle as cylinder positions (boom down, arm in,
# bucket curl against the soil, boom up, dump, back). Run alone, each motor draws from an
# ideal 650-V supply. The pumps and accumulators were chosen with `ddh size`;
# docs/models.md says where every number comes from.
name: excavator-front-ddh
description: the zonal excavator's front and its three DDH units with their drives, each motor on an ideal 650-V supply

fluid:
  density: 870 kg/m3
  bulk_modulus: 1500 MPa
  air_fraction: 0.005
  viscosity: 46 cSt

templates:
  motor: &motor                   # a 100-Nm class servo motor (typical data, not a catalogue entry)
    type: pmsm
    torque_constant: 1.9 Nm/A
    resistance: 0.16 ohm
    inductance: 2.6 mH
    inertia: 0.0135 kg.m2
    max_torque: 190 Nm
    rated_torque: 85 Nm
    max_speed: 3000 rpm
    rated_speed: 2500 rpm
    dc_voltage: 650 V
    current_sample_time: 62.5 us
  azpg: &azpg                     # Rexroth G platform external gear units (22.5...63 cm3/rev)
    type: pump
    volumetric_efficiency: 0.95
    hydromechanical_efficiency: 0.9
    rated_speed: 1500 rpm
    rated_pressure: 20 MPa
    max_pressure: 28 MPa
    drain_limit: 0.3 MPa
    drain_limit_short: 1 MPa
    min_speed: 500 rpm
    max_speed: 3000 rpm
  azmf: &azmf                     # Rexroth AZMF-12 (the seed paper's prototype 2 units)
    type: pump
    volumetric_efficiency: 0.95
    hydromechanical_efficiency: 0.88
    rated_speed: 1500 rpm
    rated_pressure: 10 MPa
    max_pressure: 20 MPa
    drain_limit: 0.3 MPa
    drain_limit_short: 1 MPa
    min_speed: 500 rpm
    max_speed: 2800 rpm
  drive: &drive
    type: drive
    feedback: wire
    max_acceleration: 0.2 m/s2
    following_error: 10 mm
    cap_pressure_limit: 22 MPa
    rod_pressure_limit: 22 MPa

nodes:
  boom_a: {volume: 1 L, initial_pressure: 0.2 MPa}     # between the pumps, accumulator A
  boom_b: {volume: 1 L, initial_pressure: 1.5 MPa}     # rod side, accumulator B
  boom_c: {volume: 1 L}                                # cap side, pump to holding valve
  boom_cap: {volume: 0.2 L}
  arm_a: {volume: 1 L, initial_pressure: 0.28 MPa}
  arm_b: {volume: 1 L, initial_pressure: 8.0 MPa}
  arm_c: {volume: 1 L}
  arm_cap: {volume: 0.2 L}
  bucket_a: {volume: 0.5 L, initial_pressure: 0.28 MPa}
  bucket_b: {volume: 0.5 L, initial_pressure: 4.5 MPa}
  bucket_c: {volume: 0.5 L}
  bucket_cap: {volume: 0.1 L}

components:
  # ---- the boom: 2 x 135/50 mm cylinders as one of the same areas
  boom_motor: *motor
  boom_p1: {<<: *azpg, shaft: boom_motor, displacement: 56 cm3/rev, a: boom_a, b: boom_c, drain: boom_a}
  boom_p2: {<<: *azpg, shaft: boom_motor, displacement: 50 cm3/rev, a: boom_b, b: boom_a, drain: boom_a}
  boom_cyl:
    type: cylinder
    piston_diameter: 190.9 mm     # 2 x 135 mm
    rod_diameter: 70.7 mm         # 2 x 50 mm
    stroke: 1.25 m
    initial_position: 0.9 m
    cap: boom_cap
    rod: boom_b
    load: front
    piston_mass: 20 kg
    friction_coulomb: 600 N
    friction_static: 900 N
    friction_viscous: 4000 N.s/m
    max_pressure: 28 MPa
  boom_lhv: {type: holding_valve, a: boom_c, b: boom_cap, diameter: 16 mm, response_time: 20 ms}
  boom_acc_a: {type: accumulator, port: boom_a, volume: 10 L, precharge: 0.16 MPa, polytropic_index: 1.4}
  boom_acc_b: {type: accumulator, port: boom_b, volume: 4 L, precharge: 0.9 MPa, polytropic_index: 1.4}
  boom_drive: {<<: *drive, motor: boom_motor, pump: boom_p1, cylinder: boom_cyl,
               holding_valve: boom_lhv, max_velocity: 90 mm/s}

  # ---- the arm: 145/50 mm
  arm_motor: *motor
  arm_p1: {<<: *azpg, shaft: arm_motor, displacement: 45 cm3/rev, a: arm_a, b: arm_c, drain: arm_a}
  arm_p2: {<<: *azpg, shaft: arm_motor, displacement: 40 cm3/rev, a: arm_b, b: arm_a, drain: arm_a}
  arm_cyl:
    type: cylinder
    piston_diameter: 145 mm
    rod_diameter: 50 mm
    stroke: 1.64 m
    initial_position: 0.4 m
    cap: arm_cap
    rod: arm_b
    load: front
    piston_mass: 10 kg
    friction_coulomb: 400 N
    friction_static: 600 N
    friction_viscous: 3000 N.s/m
    max_pressure: 28 MPa
  arm_lhv: {type: holding_valve, a: arm_c, b: arm_cap, diameter: 16 mm, response_time: 20 ms}
  arm_acc_a: {type: accumulator, port: arm_a, volume: 10 L, precharge: 0.16 MPa, polytropic_index: 1.4}
  arm_acc_b: {type: accumulator, port: arm_b, volume: 6 L, precharge: 6.3 MPa, polytropic_index: 1.4}
  arm_drive: {<<: *drive, motor: arm_motor, pump: arm_p1, cylinder: arm_cyl,
              holding_valve: arm_lhv, max_velocity: 130 mm/s}

  # ---- the bucket: 95/50 mm, on OpenHydraulics' four-bar linkage
  bucket_motor: *motor
  bucket_p1: {<<: *azmf, shaft: bucket_motor, displacement: 22.5 cm3/rev, a: bucket_a, b: bucket_c, drain: bucket_a}
  bucket_p2: {<<: *azmf, shaft: bucket_motor, displacement: 16 cm3/rev, a: bucket_b, b: bucket_a, drain: bucket_a}
  bucket_cyl:
    type: cylinder
    piston_diameter: 95 mm
    rod_diameter: 50 mm
    stroke: 0.9 m
    initial_position: 0.25 m
    cap: bucket_cap
    rod: bucket_b
    load: front
    piston_mass: 5 kg
    friction_coulomb: 300 N
    friction_static: 450 N
    friction_viscous: 2000 N.s/m
    max_pressure: 28 MPa
  bucket_lhv: {type: holding_valve, a: bucket_c, b: bucket_cap, diameter: 10 mm, response_time: 20 ms}
  bucket_acc_a: {type: accumulator, port: bucket_a, volume: 10 L, precharge: 0.16 MPa, polytropic_index: 1.4}
  bucket_acc_b: {type: accumulator, port: bucket_b, volume: 4 L, precharge: 3.6 MPa, polytropic_index: 1.4}
  bucket_drive: {<<: *drive, motor: bucket_motor, pump: bucket_p1, cylinder: bucket_cyl,
                 holding_valve: bucket_lhv, max_velocity: 120 mm/s}

  # ---- the swing: a servo motor on the bus through a 1:400 swing gear (planetary and
  # pinion on the slewing ring), its speed requested by the operator's lever
  swing_motor:                    # a 350-Nm class servo motor (typical data)
    type: pmsm
    torque_constant: 2.5 Nm/A
    resistance: 0.04 ohm
    inductance: 1.2 mH
    inertia: 0.05 kg.m2
    max_torque: 350 Nm
    rated_torque: 160 Nm
    max_speed: 3000 rpm
    rated_speed: 2000 rpm
    dc_voltage: 650 V
    speed_kp: 60 Nm.s/rad
    speed_ki: 450 Nm/rad
    converter_resistance: 0.02 ohm  # a 150-A converter
  swing_gear: {type: gearbox, input: swing_motor, ratio: 400, efficiency: 0.95, inertia: 0.01 kg.m2}
  swing:                          # OpenHydraulics' carriage about the swing axis, carrying the front
    type: swing
    shaft: swing_gear
    inertia: 108700 kg.m2
    friction_torque: 1.5 kNm
    front: front                  # whose inertia about the axis follows its pose
    front_radius: -0.164 m        # the boom foot pin, behind the axis
  swing_op:                       # 90 degrees to the truck in 4 s, and back
    type: operator
    motor: swing_motor
    swing: swing
    angle_gain: 3.8 1/rad
    angle_feedforward: 1.273 s/rad  # 400 / (3000 rpm): the gear's speed at full lever
    sample_time: 10 ms
    response_time: 0.1 s
    # 0 to 90 degrees in 4.5 s from 9 s and back from 15 s, each a half cosine sampled
    # every 0.1 s, in degrees
    angle_reference:
      [[0.0 s, 0 deg], [9.0 s, 0 deg], [9.1 s, 0.11 deg], [9.2 s, 0.44 deg], [9.3 s, 0.98 deg],
       [9.4 s, 1.74 deg], [9.5 s, 2.71 deg], [9.6 s, 3.89 deg], [9.7 s, 5.27 deg], [9.8 s, 6.84 deg],
       [9.9 s, 8.59 deg], [10.0 s, 10.53 deg], [10.1 s, 12.63 deg], [10.2 s, 14.89 deg], [10.3 s, 17.3 deg],
       [10.4 s, 19.84 deg], [10.5 s, 22.5 deg], [10.6 s, 25.27 deg], [10.7 s, 28.14 deg], [10.8 s, 31.09 deg],
       [10.9 s, 34.11 deg], [11.0 s, 37.19 deg], [11.1 s, 40.3 deg], [11.2 s, 43.43 deg], [11.3 s, 46.57 deg],
       [11.4 s, 49.7 deg], [11.5 s, 52.81 deg], [11.6 s, 55.89 deg], [11.7 s, 58.91 deg], [11.8 s, 61.86 deg],
       [11.9 s, 64.73 deg], [12.0 s, 67.5 deg], [12.1 s, 70.16 deg], [12.2 s, 72.7 deg], [12.3 s, 75.11 deg],
       [12.4 s, 77.37 deg], [12.5 s, 79.47 deg], [12.6 s, 81.41 deg], [12.7 s, 83.16 deg], [12.8 s, 84.73 deg],
       [12.9 s, 86.11 deg], [13.0 s, 87.29 deg], [13.1 s, 88.26 deg], [13.2 s, 89.02 deg], [13.3 s, 89.56 deg],
       [13.4 s, 89.89 deg], [13.5 s, 90 deg], [15.0 s, 90 deg], [15.1 s, 89.89 deg], [15.2 s, 89.56 deg],
       [15.3 s, 89.02 deg], [15.4 s, 88.26 deg], [15.5 s, 87.29 deg], [15.6 s, 86.11 deg], [15.7 s, 84.73 deg],
       [15.8 s, 83.16 deg], [15.9 s, 81.41 deg], [16.0 s, 79.47 deg], [16.1 s, 77.37 deg], [16.2 s, 75.11 deg],
       [16.3 s, 72.7 deg], [16.4 s, 70.16 deg], [16.5 s, 67.5 deg], [16.6 s, 64.73 deg], [16.7 s, 61.86 deg],
       [16.8 s, 58.91 deg], [16.9 s, 55.89 deg], [17.0 s, 52.81 deg], [17.1 s, 49.7 deg], [17.2 s, 46.57 deg],
       [17.3 s, 43.43 deg], [17.4 s, 40.3 deg], [17.5 s, 37.19 deg], [17.6 s, 34.11 deg], [17.7 s, 31.09 deg],
       [17.8 s, 28.14 deg], [17.9 s, 25.27 deg], [18.0 s, 22.5 deg], [18.1 s, 19.84 deg], [18.2 s, 17.3 deg],
       [18.3 s, 14.89 deg], [18.4 s, 12.63 deg], [18.5 s, 10.53 deg], [18.6 s, 8.59 deg], [18.7 s, 6.84 deg],
       [18.8 s, 5.27 deg], [18.9 s, 3.89 deg], [19.0 s, 2.71 deg], [19.1 s, 1.74 deg], [19.2 s, 0.98 deg],
       [19.3 s, 0.44 deg], [19.4 s, 0.11 deg], [19.5 s, 0 deg]]

  front:
    type: excavator
    boom_cylinder: boom_cyl
    arm_cylinder: arm_cyl
    bucket_cylinder: bucket_cyl
    boom_length: 7.11 m
    boom_mass: 1307 kg
    boom_cg_x: 3.44 m
    boom_cg_y: 0.65 m
    boom_inertia: 8060 kg.m2
    boom_base_x: 0.819 m
    boom_base_y: -0.725 m
    boom_rod_x: 2.85 m
    boom_rod_y: 1.18 m
    boom_retracted_length: 2.48 m
    arm_length: 3.654 m
    arm_mass: 700.5 kg
    arm_cg_x: 1.176 m
    arm_cg_y: 0.296 m
    arm_inertia: 2191 kg.m2
    arm_base_x: 4.22 m
    arm_base_y: 1.33 m
    arm_rod_x: -0.92 m
    arm_rod_y: 0.217 m
    arm_retracted_length: 2.26 m
    bucket_length: 1.4 m
    bucket_mass: 500 kg
    bucket_cg_x: 0.5 m
    bucket_cg_y: 0.3 m
    bucket_inertia: 100 kg.m2
    bucket_base_x: 0.49 m
    bucket_base_y: 0.96 m
    bucket_rod_x: -0.1795 m
    bucket_rod_y: 0.4931 m
    bucket_retracted_length: 2.30 m
    bucket_rocker_x: 2.97 m
    bucket_rocker_y: 0.13 m
    bucket_rocker_length: 0.717 m
    bucket_coupler_length: 0.674 m
    payload: 800 kg
    dig_force: [[0 s, 0 kN], [3 s, 0 kN], [3.5 s, 15 kN], [8.5 s, 15 kN], [9 s, 0 kN]]
    dig_angle: -20 deg

scenario:
  duration: 20 s
  output_interval: 10 ms
  # the cycle as extensions against time, followed linearly between the rows (the same
  # tables excavator-ls.yaml's operators follow)
  position.boom_drive: [[0 s, 0.9 m], [1 s, 0.9 m], [5.6 s, 0.5 m], [9 s, 0.5 m], [15 s, 1.0 m],
                        [15.5 s, 1.0 m], [16.7 s, 0.9 m]]
  position.arm_drive: [[0 s, 0.4 m], [2 s, 0.4 m], [7 s, 1.0 m], [13 s, 1.0 m], [18 s, 0.4 m]]
  position.bucket_drive: [[0 s, 0.25 m], [4.5 s, 0.25 m], [9 s, 0.75 m], [14 s, 0.75 m],
                          [18.5 s, 0.25 m]]
