# FuseLab's third scenario: avoid + wander + attract. Two ways from the approach corridor to the goal
# fiducial: a narrow corridor straight on, in the goal's line of sight (a bold teacher drives it), and
# a wide detour that leaves the goal's sight behind a block (a cautious teacher takes it). The learner
# must find two free weights, wander's and attract's (avoid is the reference, 1).
# World: worlds/scenario3.sdf, made with
#     fuselab world fork --name scenario3 --out worlds/scenario3.sdf
# (the generator's defaults): approach corridor 2.0 m wide along y = 0 from x = -6 to the mouth of the
# narrow corridor at (0, 0), 1.0 m wide and 3 m long; the detour (2.0 m wide) rises north from
# x -2..0 just before the mouth and runs east at y 2..4 above a block (y 0.5..2) into the goal area
# (x 3..7, y -1..4); goal fiducial id 1 at (5, 0). The laser finds the fiducial within 8 m and in its
# front 180°: from the fork (-1, 0) it is 6 m away on the axis; from x < -3 it is out of range, and
# from the detour's north leg and the east leg west of x = 2 the block hides it.
# What the weights must do (behavior vectors measured with `fuselab scan`, docs/learning.md): in
# the narrow corridor avoid pushes back with about 129 and wander pushes on with about 29 per unit
# weight, so entering it needs 29 w_wander + w_attract > 129; at the fork wander (36, 29) and avoid
# (-42, 31) both point north-east, towards the detour, so the direct way also needs the goal's pull to
# beat wander's; in the approach and the detour's legs (2 m wide, no goal in sight) wander must beat
# avoid's -29 with 56 per unit weight: w_wander > 0.5.
name: scenario3
description: avoid + wander + attract; a bold teacher drives the narrow corridor straight to the goal, a cautious one takes the wide detour out of its sight
world: worlds/scenario3.sdf
seed: 3
repetitions: 3
behaviors: [avoid, wander, attract]   # avoid is the reference: the learner finds wander's and attract's weights
methods: [knee, lsq]                   # paper and median learn pairs only
learning:
  bootstrap_resamples: 200
teacher:
  delay_s: 0.2
  noise_lin_sigma: 0.02
  noise_ang_sigma: 0.02
  style:
    cruise_speed_mps: 0.3              # the controller's v_fwd
demonstrations:
  - name: direct                       # along the axis, through the narrow corridor, to 0.6 m before the goal
    start: [-5.0, 0.0, 0]
    route: {waypoints: [[-1.0, 0.0], [4.4, 0.0]], arrival_radius_m: 0.3}
  - name: detour                       # to the fork, up the north leg, along the east leg, down to 0.6 m north of the goal
    start: [-5.0, 0.0, 0]
    route: {waypoints: [[-1.0, 0.0], [-1.0, 3.0], [5.0, 3.0], [5.0, 0.6]], arrival_radius_m: 0.3}
validation:
  max_duration_s: 60
  starts:
    - name: fork                       # where the two ways part, facing the mouth, the goal 6 m ahead
      start: [-1.0, 0.0, 0]
      judge: via
      via:
        narrow: [0.5, 2.5, -0.5, 0.5]  # inside the narrow corridor
        detour: [-2.0, 2.0, 2.0, 4.0]  # the detour where the goal is out of sight
      goal: [5.0, 0.0, 1.0]
      expect: {direct: via_narrow, detour: via_detour}
    - name: approach                   # in the approach corridor, 9 m from the goal (out of range): wander must carry the robot to the fork
      start: [-4.0, 0.0, 0]
      judge: via
      via:
        narrow: [0.5, 2.5, -0.5, 0.5]
        detour: [-2.0, 2.0, 2.0, 4.0]
      goal: [5.0, 0.0, 1.0]
      expect: {direct: via_narrow, detour: via_detour}
    - name: east_leg                   # in the detour's east leg facing east, the goal hidden by the block: both teachers' weights must get out
      start: [-0.5, 3.0, 0]
      judge: via
      via:
        narrow: [0.5, 2.5, -0.5, 0.5]
        detour: [-2.0, 2.0, 2.0, 4.0]
      goal: [5.0, 0.0, 1.0]
      expect: {direct: via_detour, detour: via_detour}
