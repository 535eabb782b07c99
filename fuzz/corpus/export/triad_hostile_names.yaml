gyrocal_spec: 1
sensor: triad
gyro: {model: "MEMS-IMU\n%{\nsystem('x')", serial: "s|n'\"#:"}
T_ref_C: 25
axes:
  x:
    parameters: {eps_K_ppm: 300, bias_deg_h: 288, ia_Y_mrad: 2.0, ia_Z_mrad: -1.0,
                 g_X_deg_h_per_g: 30, g_Y_deg_h_per_g: 5, g_Z_deg_h_per_g: -12}
    noise: {N_deg_rt_h: 0.3, B_deg_h: 8, K_deg_h_rt_h: 1}
  y:
    parameters: {eps_K_ppm: -250, bias_deg_h: -150, ia_Z_mrad: 3.0, ia_X_mrad: 0.5,
                 g_Y_deg_h_per_g: 50, g_X_deg_h_per_g: -20}
    noise: {N_deg_rt_h: 0.25, B_deg_h: 6, K_deg_h_rt_h: 1}
  z:
    parameters: {eps_K_ppm: 400, bias_deg_h: 40, ia_X_mrad: -2.5, ia_Y_mrad: 1.5, g_Z_deg_h_per_g: 12}
    noise: {N_deg_rt_h: 0.3, B_deg_h: 8, K_deg_h_rt_h: 1}
