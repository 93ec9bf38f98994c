# ANYmal B jumps in place (FORMULATION.md, reference tasks; paper sec. V-A): 2 s at
# 100 Hz, flight phase (1.0, 1.2) s, the four point feet held at the nominal stance while
# in contact and free in flight.
name: anymal_jump
robot:
  model: anymal_b
duration: 2.0
rate: 100
nominal:
  pose: standing        # the SRDF pose, the base lowered so that the feet touch z = 0
initial_configuration: nominal
contacts:
  - {frame: LF_FOOT, type: point, friction: 0.7, stance: [[0.0, 1.0], [1.2, 2.0]]}
  - {frame: RF_FOOT, type: point, friction: 0.7, stance: [[0.0, 1.0], [1.2, 2.0]]}
  - {frame: LH_FOOT, type: point, friction: 0.7, stance: [[0.0, 1.0], [1.2, 2.0]]}
  - {frame: RH_FOOT, type: point, friction: 0.7, stance: [[0.0, 1.0], [1.2, 2.0]]}
# Every link stays at or above the ground (a deviation from the paper, README): the feet,
# and the links that rest on the ground with them, in flight; `clearance: none` is the
# paper's problem.
clearance: {links: all, margin: 0.0, at: all}
solver:
  dynamics: inverse
  hessian: exact
  tolerance: 1.0e-6
