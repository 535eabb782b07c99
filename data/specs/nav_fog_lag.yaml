# A navigation-grade FOG whose own temperature lags the chamber's by a
# first-order 8 min (thermal_lag_s: 480). With testplans/thermal_chamber.yaml
# it makes the chamber log of docs/fit.md "The thermal lag": simulated, temp_C
# is the chamber's (the plan's temperature.source), and the gyro responds to
# its lagged temperature. Nominal values, no sigmas.
gyrocal_spec: 1
gyro: {model: FOG-nav-lag, serial: nominal}
T_ref_C: 25
parameters:
  eps_K_ppm:                 {value: 15.0}
  bias_deg_h:                {value: 0.05}
  theta_x_mrad:              {value: 0.0}
  theta_y_mrad:              {value: 0.0}
  eps_K_T1_ppm_per_C:        {value: 0.3}
  bias_T1_deg_h_per_C:       {value: 0.004}
  bias_T2_deg_h_per_C2:      {value: 2.0e-5}
  bias_Tdot_deg_h_per_C_min: {value: 0.02}
  thermal_lag_s:             {value: 480}
noise:
  N_deg_rt_h:         {value: 0.001}
