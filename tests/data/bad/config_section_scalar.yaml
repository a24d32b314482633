# bad: a section that should be a mapping is a number
physics: 3
