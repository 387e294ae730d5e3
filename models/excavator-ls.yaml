# excavator-ls.yaml - the conventional machine to compare the zonal excavator with: the
# same front and cycle (OpenHydraulics' Excavator example) on a load-sensing circuit: a
# diesel engine turning a variable-displacement pump with load-sensing control and a
# pressure cut-off, a relief valve, and one proportional directional valve section per
# cylinder with its individual pressure compensator and its shuttle into the LS line, an
# operator at each lever following the cycle. docs/models.md says where every number comes
# from.
name: excavator-ls
description: the OpenHydraulics excavator's front on a load-sensing circuit with a diesel engine, a 20-s dig cycle

fluid:
  density: 870 kg/m3
  bulk_modulus: 1500 MPa
  air_fraction: 0.005
  viscosity: 46 cSt

templates:
  section: &section               # a valve section: compensated meter-in, LS shuttle
    type: ls_valve
    p: pump_line
    t: tank_line
    ls: ls_line
    compensator: 0.25 MPa
    overlap: 10 %
    response_time: 30 ms
    shuttle_area: 10 mm2
    port_relief: 32 MPa
  operator: &operator
    type: operator
    sample_time: 10 ms

nodes:
  pump_line: {volume: 2 L, initial_pressure: 0.5 MPa}
  tank_line: {volume: 1 L, initial_pressure: 0.1 MPa}
  ls_line: {volume: 0.05 L, initial_pressure: 0.1 MPa}
  boom_cap: {volume: 1 L}
  boom_rod: {volume: 1 L, initial_pressure: 1.0 MPa}
  arm_cap: {volume: 1 L, initial_pressure: 1.0 MPa}
  arm_rod: {volume: 1 L}
  bucket_cap: {volume: 0.5 L, initial_pressure: 1.0 MPa}
  bucket_rod: {volume: 0.5 L}
  swing_a: {volume: 1.4 L, initial_pressure: 1.0 MPa}  # OpenHydraulics' swing lines: 2 m x 30 mm
  swing_b: {volume: 1.4 L, initial_pressure: 1.0 MPa}
  swing_motor_shaft: {domain: rotational}

components:
  diesel:                         # a 100-kW class excavator engine (typical data)
    type: engine
    inertia: 2.5 kg.m2
    governed_speed: 1432 rpm      # OpenHydraulics' pump speed, 150 rad/s
    governor_kp: 20 Nm.s/rad
    governor_ki: 200 Nm/rad
    friction_torque: 40 Nm
    viscous_friction: 0.1 Nm.s/rad
    max_torque: [[800 rpm, 450 Nm], [1200 rpm, 650 Nm], [1600 rpm, 700 Nm], [2000 rpm, 600 Nm]]
    indicated_efficiency: 0.42
  pump:
    type: ls_pump
    shaft: diesel
    inlet: tank_line
    outlet: pump_line
    ls: ls_line
    max_displacement: 250 cm3/rev
    margin: 0.3 MPa               # OpenHydraulics' PCLS pump: p_margin = 3 bar
    cutoff: 28 MPa
    response_time: 50 ms
    max_torque: 550 Nm            # the power control: 82 kW at the governed speed
    volumetric_efficiency: 0.95
    hydromechanical_efficiency: 0.92
    rated_speed: 1500 rpm
    rated_pressure: 25 MPa
    inertia: 0.05 kg.m2
  relief: {type: relief_valve, a: pump_line, b: tank_line, set_pressure: 30 MPa, override: 1 MPa, area: 200 mm2}
  ls_bleed: {type: orifice, a: ls_line, b: tank_line, diameter: 0.3 mm}
  tank: {type: tank, port: tank_line, pressure: 0.1 MPa}

  boom_v: {<<: *section, a: boom_cap, b: boom_rod, area: 200 mm2, meter_out_a: 0.2}
  arm_v: {<<: *section, a: arm_cap, b: arm_rod, area: 160 mm2, meter_out_b: 0.3}
  bucket_v: {<<: *section, a: bucket_cap, b: bucket_rod, area: 70 mm2, meter_out_a: 0.5,
             meter_out_b: 0.5}
  boom_op: {<<: *operator, valve: boom_v, cylinder: boom_cyl, gain: 20 1/m, feedforward: 8 s/m,
            reference: &boom_ref [[0 s, 0.9 m], [1 s, 0.9 m], [5.6 s, 0.5 m], [9 s, 0.5 m], [15 s, 1.0 m],
                                  [15.5 s, 1.0 m], [16.7 s, 0.9 m]]}
  arm_op: {<<: *operator, valve: arm_v, cylinder: arm_cyl, gain: 20 1/m, feedforward: 7 s/m,
           reference: &arm_ref [[0 s, 0.4 m], [2 s, 0.4 m], [7 s, 1.0 m], [13 s, 1.0 m], [18 s, 0.4 m]]}
  bucket_op: {<<: *operator, valve: bucket_v, cylinder: bucket_cyl, gain: 20 1/m, feedforward: 7 s/m,
              reference: &bucket_ref [[0 s, 0.25 m], [4.5 s, 0.25 m], [9 s, 0.75 m], [14 s, 0.75 m],
                                      [18.5 s, 0.25 m]]}

  boom_cyl:
    type: cylinder
    piston_diameter: 190.9 mm     # 2 x 135 mm
    rod_diameter: 70.7 mm         # 2 x 50 mm
    stroke: 1.25 m
    initial_position: 0.9 m
    cap: boom_cap
    rod: boom_rod
    load: front
    piston_mass: 20 kg
    friction_coulomb: 600 N
    friction_static: 900 N
    friction_viscous: 4000 N.s/m
    max_pressure: 28 MPa
  arm_cyl:
    type: cylinder
    piston_diameter: 145 mm
    rod_diameter: 50 mm
    stroke: 1.64 m
    initial_position: 0.4 m
    cap: arm_cap
    rod: arm_rod
    load: front
    piston_mass: 10 kg
    friction_coulomb: 400 N
    friction_static: 600 N
    friction_viscous: 3000 N.s/m
    max_pressure: 28 MPa
  bucket_cyl:
    type: cylinder
    piston_diameter: 95 mm
    rod_diameter: 50 mm
    stroke: 0.9 m
    initial_position: 0.25 m
    cap: bucket_cap
    rod: bucket_rod
    load: front
    piston_mass: 5 kg
    friction_coulomb: 300 N
    friction_static: 450 N
    friction_viscous: 2000 N.s/m
    max_pressure: 28 MPa


  # ---- the swing: a 130 cm3/rev fixed motor through a 1:200 swing gear on its own section,
  # with crossover reliefs (the section's port reliefs) and anti-cavitation checks
  swing_motor:                    # a swing motor of this class (typical data)
    type: pump
    shaft: swing_motor_shaft
    displacement: 130 cm3/rev
    a: swing_a
    b: swing_b
    drain: tank_line
    volumetric_efficiency: 0.95
    hydromechanical_efficiency: 0.92
    rated_speed: 1500 rpm
    rated_pressure: 25 MPa
    max_pressure: 32 MPa
    inertia: 0.02 kg.m2
  swing_gear: {type: gearbox, input: swing_motor_shaft, ratio: 200, efficiency: 0.95, inertia: 0.01 kg.m2}
  swing:                          # as in the zonal machine (units/excavator-front-ddh.yaml)
    type: swing
    shaft: swing_gear
    inertia: 108700 kg.m2
    friction_torque: 1.5 kNm
    front: front
    front_radius: -0.164 m
  swing_v: {<<: *section, a: swing_a, b: swing_b, area: 180 mm2, meter_out_a: 0.3, meter_out_b: 0.3,
            port_relief: 25 MPa}
  swing_op:
    <<: *operator
    valve: swing_v
    swing: swing
    angle_gain: 5 1/rad
    angle_feedforward: 1.2 s/rad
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
