# Procurement limits for a Table I class FOG (seed paper, Table I), for
# `gyrocal accept`. The guard band coverage_k = 2: a PASS needs the whole
# value +/- 2 sigma inside each limit.
gyrocal_limits: 1
name: FOG Table I class acceptance
limits:
  bias_deg_h:      {max_abs: 10}
  eps_K_ppm:       {max_abs: 2500}
  theta_x_mrad:    {max_abs: 6}
  theta_y_mrad:    {max_abs: 6}
  eps_K_asym_ppm:  {max_abs: 100}
  N_deg_rt_h:      {max: 0.6}
decision: {coverage_k: 2}
