# bad: a misspelt key inside a section
physics:
  dt_s: 0.01
  control_periods: 0.1
