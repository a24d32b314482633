# Not bad input: the tip guard set to 5 degrees (the ramp in ramp10.sdf rises at 10)
outcome:
  tip_angle_deg: 5
