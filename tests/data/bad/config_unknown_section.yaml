# bad: a top-level key that does not exist
physics:
  dt_s: 0.01
phyzics:
  dt_s: 0.01
