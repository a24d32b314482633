# bad: a word where a number belongs
physics:
  dt_s: fast
