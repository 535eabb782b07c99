gyrocal_limits: 1
limits:
  bias_deg_h: {max_abs: 10}
decision: {coverage_k: 0}
