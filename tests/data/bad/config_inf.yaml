# bad: infinity for a number
sensors:
  laser:
    max_range_m: .inf
