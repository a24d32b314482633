# bad: NaN for a number
drive:
  max_v_mps: .nan
