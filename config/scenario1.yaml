# The paper's first scenario (§5.3, Table 1 top): avoid + wander in three parallel corridors.
# World: worlds/scenario1.sdf (fuselab world corridors, defaults): corridors along +x from x = 0 to
# x = 5 m, clear widths 0.7 m (narrow, y = −3), 1.2 m (medium, y = 0) and 2.0 m (wide, y = 3); start
# area west, goal fiducial at (7, 0). Why these widths: with the paper's fields the wander weight a
# centred robot needs to keep going forward is w*(W) = 2(1/h − 1 + h/4)/h for half-width h = W/2
# (the avoid sum over the readings that hit the walls against the wander sum over the free ones):
# 11.1 for 0.7 m, 2.7 for 1.2 m, 0.5 for 2.0 m; driven from 0.6 m inside, the Pioneer traverses from
# about 13, 3.5 and 0.6 (measured with fuselab drive; at the threshold the outcome flips back and
# forth: 2 traverses the medium one, 3 does not). The steps are the paper's (7.8–14.4 / 3.2–3.8 /
# 0.4–0.6), and they are wide enough apart that the paper's mean weight of a medium demonstration
# (10–17: its heavy tail) still refuses the narrow corridor most of the time; with a 0.8 m narrow
# corridor (threshold ~9) it entered it in 3 of 3 repetitions. A Pioneer (0.38 m across) fits the
# narrow corridor with 16 cm to spare on each side.
name: scenario1
description: avoid + wander; the teacher drives through the narrow, the medium or the wide corridor
world: worlds/scenario1.sdf
seed: 1
repetitions: 3
behaviors: [avoid, wander]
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
# Generalisation (beyond the paper): the default method's controllers in generated single corridors
# (fuselab world corridors --widths W) every 0.1 m from 0.6 to 2.4 m, started 0.6 m inside on the
# axis. Expected: traverse iff the width is at least the demonstrated one. Below each demonstrated
# width a band of 0.1 m is run but not judged: the learned weight is margin × knee, between
# 1.25 / 1.128 = 1.11 and 1.25 / 1.061 = 1.18 times the demonstrated corridor's closed-loop threshold
# (the calibration's ratios), and the threshold falls by a factor e^(s·ΔW) per ΔW of width with a
# measured log-slope s of 1.9–2.8 per m (docs/learning.md), so corridors down to
# ln(1.18)/1.9 = 0.09 m narrower may be entered.
generalization:
  demonstrated_width_m: {narrow: 0.7, medium: 1.2, wide: 2.0}
  band_m: 0.1
  clearance_m: 0.05
