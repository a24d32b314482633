# bad: an unknown solver name
physics:
  solver: magic
