physics:
  dt_s: 0.005
  control_period_s: 0.1
drive:
  max_v_mps: 0.5
