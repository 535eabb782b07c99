gyrocal_spec: 1
gyro:
  model: FOG-TableI
  serial: TableI-nominal
T_ref_C: 25
parameters:
  eps_K_ppm:
    value: 2000
  bias_deg_h:
    value: 6
  theta_x_mrad:
    value: 5
  theta_y_mrad:
    value: -5
  eps_K_T1_ppm_per_C:
    value: 0
  eps_K_asym_ppm:
    value: 0
  eps_K_nl2_ppm:
    value: 0
  eps_K_nl3_ppm:
    value: 0
  bias_T1_deg_h_per_C:
    value: 0
  bias_T2_deg_h_per_C2:
    value: 0
  bias_Tdot_deg_h_per_C_min:
    value: 0
noise:
  Q_arcsec:
    value: 0
  N_deg_rt_h:
    value: 0.6
  B_deg_h:
    value: 0
  K_deg_h_rt_h:
    value: 0
  R_deg_h2:
    value: 0
  markov_sigma_deg_h:
    value: 0
  markov_tau_s:
    value: 1000
