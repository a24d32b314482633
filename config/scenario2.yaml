# The paper's second scenario (§5.3, Table 1 bottom): avoid + attract; the goal fiducial behind a
# narrow corridor through a block of obstacles, with a way around it.
# World: worlds/scenario2.sdf (fuselab world gap, defaults): the corridor's mouth at (0, 0), clear
# width 1.0 m, 4.0 m long along +x; the block spans y −2.5..2.5; the bypass runs north of it
# (y 2.5..5.5); goal fiducial (id 1) at (6, 0), start area west. Why 1.0 m: inside it the avoid sum
# of a centred robot is about 129 (the readings within 2 m of walls 0.5 m away), and at the mouth the
# block's face adds to it: from 1.2 m before the mouth the Pioneer pushes through with an attract
# weight of 145, not with 140 (measured with fuselab drive) — between the paper's "avoid corridor"
# 119–132 and "traverse" 196–215. Why 4 m long: the teacher's records inside the corridor are the
# ones that say "attract beats avoid here"; with a 2 m corridor the approach and the goal area
# outnumbered them and every method learned weights below the threshold. The goal counts as reached
# within 1 m of the fiducial's axis: approaching it, the robot's own avoid field grows (the fiducial
# is an obstacle too), and the paper's weights stop it short of contact.
name: scenario2
description: avoid + attract; teacher A drives through the narrow corridor to the goal, teacher B goes around
world: worlds/scenario2.sdf
seed: 2
repetitions: 3
behaviors: [avoid, attract]
methods: [paper, median, lsq, knee]
learning:
  outlier_bound: 1000
  bootstrap_resamples: 200
teacher:
  delay_s: 0.2
  noise_lin_sigma: 0.02
  noise_ang_sigma: 0.02
  style:
    cruise_speed_mps: 0.3
demonstrations:
  - name: traverse
    start: [-3.0, 0.0, 0]
    route: {waypoints: [[-1.0, 0.0], [5.45, 0.0]], arrival_radius_m: 0.3}
  - name: avoid
    start: [-3.0, 0.0, 0]
    route: {waypoints: [[-1.0, 0.0], [-1.0, 4.0], [5.0, 4.0], [5.6, 0.6]], arrival_radius_m: 0.3}
validation:
  max_duration_s: 60
  starts:
    - name: gap
      start: [-1.2, 0.0, 0]
      judge: goal
      goal: [6.0, 0.0, 1.0]
      expect: {traverse: reached_goal, avoid: stopped}
    - name: open
      start: [5.0, 3.5, -75]
      judge: goal
      goal: [6.0, 0.0, 1.0]
      expect: {traverse: reached_goal, avoid: reached_goal}
