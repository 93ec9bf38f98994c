# TALOS jumps 0.20 m forward (FORMULATION.md, reference tasks; paper sec. V-A): 1.2 s at
# 125 Hz, flight phase (0.5, 0.8) s, the soles as 0.20 m x 0.10 m surface contacts (contact
# wrench cones), landing 0.20 m ahead of the start. torso_2, the head and the grippers are
# locked (the bundled model's defaults), leaving 27 joints.
name: talos_jump
robot:
  model: talos
duration: 1.2
rate: 125
nominal:
  pose: half_sitting    # the base lowered so that the soles touch z = 0
initial_configuration: nominal
contacts:
  - frame: left_sole_link
    type: surface
    sole: [0.20, 0.10]
    friction: 0.7
    stance:
      - {from: 0.0, to: 0.5}
      - {from: 0.8, to: 1.2, shift: [0.20, 0.0, 0.0]}
  - frame: right_sole_link
    type: surface
    sole: [0.20, 0.10]
    friction: 0.7
    stance:
      - {from: 0.0, to: 0.5}
      - {from: 0.8, to: 1.2, shift: [0.20, 0.0, 0.0]}
# Every link stays at or above the ground (a deviation from the paper, README): the soles,
# and the ankles that rest on the ground with them, in flight; `clearance: none` is the
# paper's problem.
clearance: {links: all, margin: 0.0, at: all}
# torq's method with the physical scaling (contact forces over the robot's weight) solves
# it in 8 (inverse) and 14 (forward) iterations; Ipopt takes hundreds here (README), and
# torq's method with the gradient-based scaling fails the forward formulation.
solver:
  solver: torq
  scaling: physical
  dynamics: inverse
  hessian: exact
  tolerance: 1.0e-6
