# FuseLab's Pioneer 3-DX (MobileRobots/Adept) with a SICK LMS-200 laser, two sonar rings and a
# Canon VC-C4 PTZ camera. Units are in the key names (_m, _s, _deg, _hz ...); sources of the numbers
# in docs/robot.md. Every key is optional: a missing one keeps the default shown here.
urdf: models/pioneer3dx/pioneer3dx.urdf

physics:
  dt_s: 0.03333333333333333  # physics step, 1/30 s: three to a control tick (docs/robot.md)
  control_period_s: 0.1      # one control tick (sense, behave, command, learn, record): the laser's 10 Hz
  gravity_mps2: 9.81
  solver: dantzig            # exact mixed-LCP solve per island (sequential_impulse: Bullet's default)
  solver_iterations: 10
  global_cfm: 1.0e-6         # constraint force mixing (s/kg): keeps the LCP regular, no Dantzig fallbacks (docs/robot.md)
  ground_friction: 0.9

robot:
  friction: 0.9              # rubber tyres on a floor
  wheel_contact_threshold_m: 0.0005  # a wheel's contact points higher than this above the ground are not solved (docs/robot.md)
  # The PTZ head moves by position command (its pose matters to the camera, its 0.4 kg not to the
  # dynamics); the rear caster is an ideal free caster: it carries weight, passes no horizontal force.
  kinematic_joints: [ptz_pan_joint, ptz_tilt_joint, caster_swivel_joint, caster_wheel_joint]
  link_friction:
    caster_wheel: 0.0

drive:
  left_wheel_joint: left_wheel_joint
  right_wheel_joint: right_wheel_joint
  max_v_mps: 1.2             # spec sheet
  max_omega_deg_s: 300       # spec sheet
  accel_mps2: 0.3            # ARIA p3dx.p TransAccel 300 mm/s²
  decel_mps2: 0.3            # ARIA p3dx.p TransDecel
  rot_accel_deg_s2: 100      # ARIA p3dx.p RotAccel
  max_wheel_torque_Nm: 5.0   # below the ~6.4 N m the tyres transmit: a blocked robot spins its wheels
  odom_sigma_lin: 0.01       # odometry: σ of a wheel's travel per √m
  odom_sigma_ang: 0.01

mounts:
  laser_link: laser
  sonar_link_prefix: sonar_
  ptz_pan_joint: ptz_pan_joint
  ptz_tilt_joint: ptz_tilt_joint
  camera_link: camera

sensors:
  laser:
    samples: 181             # 1° over 180°; 361 and 721 for 0.5° and 0.25°
    fov_deg: 180
    max_range_m: 8.0         # the LMS-200's 8 m mode (8.191 m raw)
    rate_hz: 10
  fiducial:
    max_range_m: 8.0         # the paper's fiducial range
  sonar:
    transducers: 16
    rate_hz: 10

camera:
  width: 320
  height: 240
  frame_rate_hz: 2

identification:
  mode: laser                # laser: the world's fiducial id; camera: the PTZ turns, zooms and reads the bands
  match_radius_m: 0.3        # camera mode: a detection this close to an identified beacon takes its id
  camera:
    beacon_height_m: 0.6     # the three bands together: a fuselab world beacon is 0.6 m tall, a third a band
    beacon_center_z_m: 0.30
    confirm_frames: 2        # consecutive frames that must agree
    max_frames: 6
    timeout_s: 6.0

controller:
  v_fwd_mps: 0.3
  v_rev_mps: 0.15
  omega_turn_deg_s: 45
  k_omega: 1.0

teleop:
  v_max_mps: 1.2
  omega_max_deg_s: 300

outcome:
  stall_window_s: 5.0
  stall_distance_m: 0.05
  tip_angle_deg: 45
