# scenario 3 in a world whose goal fiducial was taken out (bad input: attract has no goal)
name: scenario3
description: avoid + wander + attract; a bold teacher drives the narrow corridor straight to the goal, a cautious one takes the wide detour out of its sight
world: scenario3_no_goal.sdf
seed: 3
repetitions: 3
behaviors: [avoid, wander, attract]   # avoid is the reference: the learner finds wander's and attract's weights
methods: [knee, lsq]                   # paper and median learn pairs only
default_method: lsq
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
