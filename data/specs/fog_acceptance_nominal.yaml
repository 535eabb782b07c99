# A navigation-grade FOG's nominal, for plan design (docs/plan-design.md):
# eps_K 50 ppm, bias 0.5 deg/h, misalignment 0.5/-0.5 mrad, angle random walk
# N = 0.003 deg/sqrt(h), bias instability B = 0.01 deg/h. Written by hand
# (the example of docs/plan-design.md); its limits are
# testplans/limits_fog_acceptance.yaml.
gyrocal_spec: 1
gyro: {model: FOG-nav, serial: nominal}
T_ref_C: 25
parameters:
  eps_K_ppm:                 {value: 50.0}
  bias_deg_h:                {value: 0.5}
  theta_x_mrad:              {value: 0.5}
  theta_y_mrad:              {value: -0.5}
  eps_K_T1_ppm_per_C:        {value: 0.0}
  eps_K_asym_ppm:            {value: 0.0}
  eps_K_nl2_ppm:             {value: 0.0}
  eps_K_nl3_ppm:             {value: 0.0}
  bias_T1_deg_h_per_C:       {value: 0.0}
  bias_T2_deg_h_per_C2:      {value: 0.0}
  bias_Tdot_deg_h_per_C_min: {value: 0.0}
noise:
  Q_arcsec:           {value: 0.0}
  N_deg_rt_h:         {value: 0.003}
  B_deg_h:            {value: 0.01}
  K_deg_h_rt_h:       {value: 0.0}
  R_deg_h2:           {value: 0.0}
  markov_sigma_deg_h: {value: 0.0}
  markov_tau_s:       {value: 1000.0}
