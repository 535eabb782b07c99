# The Table I gyro (specs/table1_fog.yaml) with every deterministic term of
# the model non-zero, for the tests and the uncertainty validation
# (bench/validate_fit.cpp): values chosen by hand, large enough that a
# campaign determines each term, small enough for a real FOG.
gyrocal_spec: 1
gyro: {model: FOG-TableI, serial: all-terms}
T_ref_C: 25
full_scale_deg_s: 300
parameters:
  eps_K_ppm:                 {value: 2000.0}
  bias_deg_h:                {value: 6.0}
  theta_x_mrad:              {value: 5.0}
  theta_y_mrad:              {value: -5.0}
  eps_K_T1_ppm_per_C:        {value: 4.5}
  eps_K_asym_ppm:            {value: 150.0}
  eps_K_nl2_ppm:             {value: -60.0}
  eps_K_nl3_ppm:             {value: 35.0}
  bias_T1_deg_h_per_C:       {value: 0.03}
  bias_T2_deg_h_per_C2:      {value: -0.002}
  bias_Tdot_deg_h_per_C_min: {value: 0.8}
noise:
  Q_arcsec:           {value: 0.0}
  N_deg_rt_h:         {value: 0.6}
  B_deg_h:            {value: 0.0}
  K_deg_h_rt_h:       {value: 0.0}
  R_deg_h2:           {value: 0.0}
  markov_sigma_deg_h: {value: 0.0}
  markov_tau_s:       {value: 1000.0}
