gyrocal_limits: 1
limits:
  bias_deg_h: {max_abs: 1.5}
