# The fibre-optic gyro of Table I of the seed paper ("Unified Gyro Error
# Model", du Plessis), as a gyrocal spec. Reading of the table (DESIGN §3):
#   - Bias (D) 6 deg/h                     -> bias_deg_h: 6
#   - Scale factor error 2000 PPM          -> eps_K_ppm: 2000 (positive eps_K makes
#                                            the output smaller than the input)
#   - Axis misalignment +/-5 mrad          -> theta_x_mrad: +5, theta_y_mrad: -5
#                                            (one of each sign: an assumption; the
#                                            table gives only the magnitude)
#   - "Random walk <= 0.6 deg/sqrt(h)"     -> angle random walk N_deg_rt_h: 0.6
#                                            (deg/sqrt(h) is the unit of N; taken at
#                                            the bound)
#   - "Random walk correlation time 1000 s" -> a separate first-order Gauss-Markov
#                                            term with markov_tau_s: 1000. Table I
#                                            gives no sigma for it, so
#                                            markov_sigma_deg_h is 0 here: set it to
#                                            simulate the term.
# Terms Table I does not list (temperature, asymmetry, nonlinearity, Q, B, K, R)
# are zero. No sigmas: these are nominal values, not estimates.
# With these values compensation is the paper's eq. (27):
#   I_hat = (1 + 2000e-6) * w_out - 6
gyrocal_spec: 1
gyro: {model: FOG-TableI, serial: TableI-nominal}
T_ref_C: 25
parameters:
  eps_K_ppm:                 {value: 2000.0}
  bias_deg_h:                {value: 6.0}
  theta_x_mrad:              {value: 5.0}
  theta_y_mrad:              {value: -5.0}
  eps_K_T1_ppm_per_C:        {value: 0.0}
  eps_K_asym_ppm:            {value: 0.0}
  eps_K_nl2_ppm:             {value: 0.0}
  eps_K_nl3_ppm:             {value: 0.0}
  bias_T1_deg_h_per_C:       {value: 0.0}
  bias_T2_deg_h_per_C2:      {value: 0.0}
  bias_Tdot_deg_h_per_C_min: {value: 0.0}
noise:
  Q_arcsec:           {value: 0.0}
  N_deg_rt_h:         {value: 0.6}
  B_deg_h:            {value: 0.0}
  K_deg_h_rt_h:       {value: 0.0}
  R_deg_h2:           {value: 0.0}
  markov_sigma_deg_h: {value: 0.0}
  markov_tau_s:       {value: 1000.0}
