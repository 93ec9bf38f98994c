# KUKA iiwa traces a circle with its end effector (FORMULATION.md, reference tasks; paper
# sec. V-A): [0.5, 0.2 cos(theta), 0.8 + 0.2 sin(theta)], theta from 0 to 2 pi over 2 s,
# position only, at all 301 knots.
name: iiwa_circle
robot:
  model: iiwa14
duration: 2.0
rate: 150
# The initial guess at every knot (the task's choice, FORMULATION.md): an elbow-up posture
# with the end effector at the centre of the circle.
nominal:
  configuration: [0.0, 0.0, 0.0, -1.34, 0.0, 0.8, 0.0]
targets:
  - frame: iiwa_link_ee
    at: all
    circle:
      center: [0.5, 0.0, 0.8]
      radius: 0.2
      axes: [[0, 1, 0], [0, 0, 1]]
solver:
  dynamics: inverse
  hessian: exact
  tolerance: 1.0e-6
