# bad: kinematic_joints must be a list of names, not a list of lists
robot:
  kinematic_joints: [[a, b]]
