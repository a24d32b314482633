# scenario1 whose generalisation section misses the medium demonstration's width
name: scenario1
description: avoid + wander; the teacher drives through the narrow, the medium or the wide corridor
world: worlds/scenario1.sdf
seed: 1
repetitions: 3
behaviors: [avoid, wander]
methods: [paper, median, lsq, knee]
default_method: knee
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
  - name: narrow
    start: [-3.0, 0.0, 0]
    route: {waypoints: [[-1.5, -3.0], [5.5, -3.0], [6.5, -1.0]], arrival_radius_m: 0.35}
  - name: medium
    start: [-3.0, 0.0, 0]
    route: {waypoints: [[-1.5, 0.0], [6.2, 0.0]], arrival_radius_m: 0.35}
  - name: wide
    start: [-3.0, 0.0, 0]
    route: {waypoints: [[-1.5, 3.0], [5.5, 3.0], [6.5, 1.0]], arrival_radius_m: 0.35}
validation:
  max_duration_s: 60
  starts:
    - name: narrow
      start: [0.6, -3.0, 0]
      judge: corridor
      exit: [5.3, 9.0, -4.1, 4.1]
      back_out: [-4.0, -0.2, -4.1, 4.1]
      expect: {narrow: traversed, medium: refused, wide: refused}
    - name: medium
      start: [0.6, 0.0, 0]
      judge: corridor
      exit: [5.3, 9.0, -4.1, 4.1]
      back_out: [-4.0, -0.2, -4.1, 4.1]
      expect: {narrow: traversed, medium: traversed, wide: refused}
    - name: wide
      start: [0.6, 3.0, 0]
      judge: corridor
      exit: [5.3, 9.0, -4.1, 4.1]
      back_out: [-4.0, -0.2, -4.1, 4.1]
      expect: {narrow: traversed, medium: traversed, wide: traversed}
generalization:
  demonstrated_width_m: {narrow: 0.7, wide: 2.0}
  band_m: 0.1
  clearance_m: 0.05
