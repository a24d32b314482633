# bad: a laser with no samples
sensors:
  laser:
    samples: 0
