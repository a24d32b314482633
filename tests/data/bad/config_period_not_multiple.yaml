# bad: the control period is not a whole number of physics steps
physics:
  dt_s: 0.03
  control_period_s: 0.1
