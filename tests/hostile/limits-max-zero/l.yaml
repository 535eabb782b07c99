# Procurement limits for a Table I class FOG (seed paper, Table I), for
# `gyrocal accept`. The ISO 14253-1 three-way rule with coverage_k = 2: PASS
# when the whole value +/- 2 sigma lies inside a limit, FAIL when it lies
# wholly outside, else INCONCLUSIVE.
gyrocal_limits: 1
name: FOG Table I class acceptance
limits:
  bias_deg_h:      {max_abs: 10}
  eps_K_ppm:       {max_abs: 2500}
  theta_x_mrad:    {max_abs: 6}
  theta_y_mrad:    {max_abs: 6}
  eps_K_asym_ppm:  {max_abs: 100}
  N_deg_rt_h: {max: 0}
decision: {coverage_k: 2, rule: iso14253}
