# bad: a negative physics step
physics:
  dt_s: -0.01
