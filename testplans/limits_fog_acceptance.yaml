# Procurement limits of a navigation-grade FOG (the plan-design example,
# docs/plan-design.md; its nominal is data/specs/fog_acceptance_nominal.yaml).
# The ISO 14253-1 three-way rule with coverage_k = 2.
gyrocal_limits: 1
name: FOG navigation-grade acceptance
limits:
  eps_K_ppm:   {max_abs: 500}
  bias_deg_h:  {max_abs: 1.5}
  N_deg_rt_h:  {max: 0.005}
  B_deg_h:     {max: 0.02}
decision: {coverage_k: 2, rule: iso14253}
