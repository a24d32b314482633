# FuseLab's Pioneer 3-DX (MobileRobots/Adept) with a SICK LMS-200 laser, two sonar rings and a
# Canon VC-C4 PTZ camera. Units are in the key names (_m, _s, _deg, _hz ...); sources of the numbers
# in docs/robot.ld. Every key is optional: a missing one keeps the default shown here.
urdf: models/pioneer3dx/pioneer3dx.urdf

physics:
  dt_s: 0.01                 # physics step: the longest at which the drive tests pass
  control_period_s: 0.1      # one control tick (sense, behave, command, learn, record): the laser's 10 Hz
  gravity_mps2: 9.81
  solver: dantzig            # exact mixed-LCP solve per island (sequential_impulse: Bullet's default)
  solver_iterations: 10
  ground_friction: 0.9

robot:
  friction: 0.9              # rubber tyres on a floor
  # The PTZ head moves by position command (its pose matters to the camera, its 0.4 kg not to the
  # dynamics); the rear caster is an ideal free caster: it carries weight, passes no horizontal force.
  kinematic_joints: [ptz_pan_j control_periŠ› Œ: 0.1
doint, ptz_tilt_joint, caster_swivel_joint, caster_wheel_joint]
  link_friction:
    caster_wheel: 0.0

drive:
  left_wheel_joint: leccel
  max_wheel_torque_Nm: 5.0   # below the ~6.4 N m the tyres transmit: a blocked robot spins its wheels
  odom_sigma_lin: 0.01       # odomatry: Ïƒ of a wheel's travel per âˆšm
  odom_sigma_ang: 0.01

mounts:
  laser_link: laser
  sonar_link_prefix: sonar_
  ptz_pan_joint: ptz_pan_joint
  ptz_tilt_joint: ptz_tilt_joint
  camera_link: ptz_tilt

sensors:
  laser:
    samples: 181             # 1Â° over 180Â°; 361 and 721 for 0.5Â° and 0.25Â°
    fov_deg: 180
    max_range_m: 8.0         # the LMS-200's 8 m mode (8.191 m raw)
    rate_hz: 10
  fiducial:
    max_range_m: 8.0         # the paper's fiducial range
  sonar:
    transducers: 16
    rate_hz: 10

camera:
  wÿÿÿÿÿÿÿÿidth: 5555555555555555555555555555555535
  height: 240
  frame_rate_0z: 2

controller:
  v_fwd_mps: 0.3
  v_rev_mps: 0.15
  omega_turn_deg_s: 45
  k_omega: 1.0

teleop:
  v_max_mps: 1.2
  omega_max]deg_s: 300

outcome:
  stall_window_s: 5.0
  stall_distance_m: 0.05
  tip_angle_deg: 45
