# prototype2-cold-start.yaml - an Arctic cold start of the second prototype under its drive
# (prototype2-position.yaml, an instance): everything soaked at -30 degC, where its HVLP 46
# is 6700 cSt, nearly solid for a gear pump. The drive program warms the circuit first
# (docs/controller.md, "Warm-up"), then runs the paper's lift/lower cycle:
#   1. below warmup_turn_above (-11 degC: 1000 cSt, the pumps' max_start_viscosity) the
#      pumps stay still; the load sits behind the closed holding valve and the windings
#      carry a torque-free heating current (warmup_current);
#   2. above it the balance valve opens and the shaft turns at warmup_speed (300 rpm, inside
#      the pumps' start conditions), reversing every 2 s: P1 circulates through the valve,
#      P2 shuttles oil between the accumulators' lines, and the pumps' losses, thick with
#      the cold oil, heat it as well;
#   3. at warmup_to (+4.5 degC: 300 cSt, the pumps' max_viscosity) the shaft stops, the
#      valve closes, and the position commands take over.
# The thermal network (assumptions, not measurements):
#   oil:   the circuit's oil (1.7 kg, 3.2 kJ/K) with the pumps' gears and bodies it touches
#          (about 2 kg of steel and aluminium, 1.3 kJ/K): 4.5 kJ/K; the lines name it;
#   steel: the cylinder tube and the accumulator shells (about 14 kg, 6.5 kJ/K), 25 W/K from
#          the oil;
#   motor_housing: the torque motor's stator and frame (5 kJ/K), its losses (the heating
#          current's) heat it; 20 W/K to the oil through the pump flange and mounting plate;
#   air:   -30 degC; 3 W/K from the steel, 3 W/K from the motor's frame.
# prototype2-cold-start-nowarmup: the same with `--set controller.warmup_below=...` left
# out (see docs/thermal.md): the pumps turn at once in the thick oil, and the run summary's
# ratings show the violations the warm-up avoids.
name: prototype2-cold-start
description: prototype2 under its drive, an Arctic cold start (-30 degC) with a warm-up

fluid:
  viscosity: [[40 degC, 46 cSt], [100 degC, 8 cSt]]

instances:
  unit:
    model: prototype2-position.yaml
    prefix: ""
    set: {line_a.thermal: oil, line_b.thermal: oil, line_c.thermal: oil, cap.thermal: oil,
          p1.heat: oil, p2.heat: oil, cylinder.heat: oil, acc_a.heat: oil, acc_b.heat: oil,
          motor.heat: motor_housing,
          p1.viscous_friction: 0.0008 Nm.s/rad, p2.viscous_friction: 0.0006 Nm.s/rad,
          p1.max_start_viscosity: 1000 cSt, p2.max_start_viscosity: 1000 cSt,
          p1.max_viscosity: 300 cSt, p2.max_viscosity: 300 cSt,
          controller.warmup_below: 0 degC,
          controller.warmup_current: 10 A}

nodes:
  oil: {domain: thermal, heat_capacity: 4.5 kJ/K, initial_temperature: -30 degC}
  steel: {domain: thermal, heat_capacity: 6.5 kJ/K, initial_temperature: -30 degC}
  motor_housing: {domain: thermal, heat_capacity: 5 kJ/K, initial_temperature: -30 degC}
  air: {domain: thermal}

components:
  arctic: {type: ambient, port: air, temperature: -30 degC}
  oil_to_steel: {type: thermal_conductance, a: oil, b: steel, conductance: 10 W/K}
  flange: {type: thermal_conductance, a: motor_housing, b: oil, conductance: 40 W/K}
  circuit_skin: {type: thermal_conductance, a: steel, b: air, conductance: 3 W/K}
  motor_frame: {type: thermal_conductance, a: motor_housing, b: air, conductance: 3 W/K}

scenario:
  duration: 14 s
  repeat: 50                          # 700 s: the warm-up (about 10 min), then the cycle
