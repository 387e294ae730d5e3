# excavator-ls-levelling.yaml - the conventional excavator (excavator-ls.yaml, an instance
# of it under its own names) levelling as excavator-zonal-levelling.yaml does: the bucket
# tip drawn 3.5 m towards the machine at 3.0 m below the boom's foot pin against 5 kN of
# soil, and back 0.1 m higher, its operators following the same extension tables.
name: excavator-ls-levelling
description: the conventional excavator levelling, its bucket tip drawn in at a constant height
instances:
  machine:
    model: excavator-ls.yaml
    prefix: ""
    set:
      swing_op.angle_reference: [[0 s, 0 deg], [20 s, 0 deg]]  # the swing held
      boom_cyl.initial_position: 0.457 m
      arm_cyl.initial_position: 0.3 m
      bucket_cyl.initial_position: 0.5684 m
      front.dig_force: [[0 s, 0 kN], [1 s, 0 kN], [1.5 s, 5 kN], [8.5 s, 5 kN], [9 s, 0 kN]]
      front.dig_angle: -10 deg
      boom_op.reference: [[0 s, 0.4570 m], [1 s, 0.4570 m], [2 s, 0.4989 m], [3 s, 0.5340 m], [4 s, 0.5635 m], [5 s, 0.5877 m], [6 s, 0.6061 m], [7 s, 0.6175 m], [8 s, 0.6198 m], [9 s, 0.6088 m], [10 s, 0.7088 m], [11 s, 0.7198 m], [12 s, 0.7175 m], [13 s, 0.7061 m], [14 s, 0.6877 m], [15 s, 0.6635 m], [16 s, 0.6340 m], [17 s, 0.5989 m], [18 s, 0.5570 m], [19.5 s, 0.4570 m]]
      arm_op.reference: [[0 s, 0.3000 m], [1 s, 0.3000 m], [2 s, 0.4250 m], [3 s, 0.5500 m], [4 s, 0.6750 m], [5 s, 0.8000 m], [6 s, 0.9250 m], [7 s, 1.0500 m], [8 s, 1.1750 m], [9 s, 1.3000 m], [10 s, 1.3000 m], [11 s, 1.1750 m], [12 s, 1.0500 m], [13 s, 0.9250 m], [14 s, 0.8000 m], [15 s, 0.6750 m], [16 s, 0.5500 m], [17 s, 0.4250 m], [18 s, 0.3000 m]]
      bucket_op.reference: [[0 s, 0.5684 m], [1 s, 0.5684 m], [2 s, 0.5153 m], [3 s, 0.4627 m], [4 s, 0.4091 m], [5 s, 0.3537 m], [6 s, 0.2955 m], [7 s, 0.2340 m], [8 s, 0.1691 m], [9 s, 0.1014 m], [10 s, 0.1014 m], [11 s, 0.1691 m], [12 s, 0.2340 m], [13 s, 0.2955 m], [14 s, 0.3537 m], [15 s, 0.4091 m], [16 s, 0.4627 m], [17 s, 0.5153 m], [18 s, 0.5684 m]]
