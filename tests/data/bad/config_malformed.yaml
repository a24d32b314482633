# bad: the YAML does not parse (a mapping inside a flow sequence, unclosed)
physics:
  dt_s: [0.01
  gravity_mps2: 9.81
