# The paper's second scenario (§5.3, Table 1 bottom): avoid + attract; the goal fiducial behind a
# narrow corridor through a block of obstacles, with a way around it.
# World: worlds/scenario2.sdf (fuselab world gap, defaults): the corridor's mouth at (0, 0), clear
# width 1.0 m, 2.0 m long along +x; the block spans y −2.5..2.5; the bypass runs north of it
# (y 2.5..5.5); goal fiducial (id 1) at (4, 0), start area west. Why 1.0 m: inside it the avoid sum
# of a centred robot is about 129 (the readings within 2 m of walls 0.5 m away), so an attract weight
# must exceed ~130 to push through — between the paper's "avoid corridor" 119–132 and "traverse"
# 196–215 weights, and a Pioneer passes with 31 cm to spare on each side.
name: scenario2
description: avoid + attract; teacher A drives through the narrow corridor to the goal, teacher B goes around
world: worlds/scenario2.sdf
seed: 2
repetitions: 3
behaviors: [avoid, attract]
methods: [paper, median, lsq]
default_method: lsq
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
    route: {waypoints: [[-1.0, 0.0], [3.45, 0.0]], arrival_radius_m: 0.3}
  - name: avoid
    start: [-3.0, 0.0, 0]
    route: {waypoints: [[-1.0, 0.0], [-1.0, 4.0], [3.0, 4.0], [3.6, 0.6]], arrival_radius_m: 0.3}
validation:
  max_duration_s: 60
  starts:
    - name: gap
      start: [-1.2, 0.0, 0]
      judge: goal
      goal: [4.0, 0.0, 0.6]
      expect: {traverse: reached_goal, avoid: stopped}
    - name: open
      start: [3.0, 3.5, -75]
      judge: goal
      goal: [4.0, 0.0, 0.6]
      expect: {traverse: reached_goal, avoid: reached_goal}
