# Complete acceptance campaign: the other plans of this folder in one run,
# shortened so that the whole campaign takes 86 minutes.
#   - rate table, IRA up, +/- 1, 10, 100, 300 deg/s: eps_K0, asymmetry,
#     nonlinearity, bias
#   - IRX up and IRY up at +/- 300 deg/s: theta_y, theta_x
#   - six positions: bias, Earth-rate check
#   - soak at -10, 10, 40, 60 degC with +/-100 deg/s and static: bias_T1,
#     bias_T2, eps_K_T1
#   - ramp up and down at 1 degC/min: bias_Tdot
#   - 30 min static drift (allan: true): N, B and the short-tau noise terms
# Every deterministic parameter of the model is determined by this plan.
# 20 Hz keeps the simulated sample campaign in data/ small; a lab records at
# its gyro's own rate.
gyrocal_plan: 1
name: acceptance campaign
site: {latitude_deg: -26.18}
sample_rate_hz: 20
T_ref_C: 25
settle_s: 5
stations:
  - {id: sf+1,       mount: {IRA: up, IRX: east},   table_rate_deg_s: 1,    duration_s: 60}
  - {id: sf-1,       mount: {IRA: up, IRX: east},   table_rate_deg_s: -1,   duration_s: 60}
  - {id: sf+10,      mount: {IRA: up, IRX: east},   table_rate_deg_s: 10,   duration_s: 60}
  - {id: sf-10,      mount: {IRA: up, IRX: east},   table_rate_deg_s: -10,  duration_s: 60}
  - {id: sf+100,     mount: {IRA: up, IRX: east},   table_rate_deg_s: 100,  duration_s: 60}
  - {id: sf-100,     mount: {IRA: up, IRX: east},   table_rate_deg_s: -100, duration_s: 60}
  - {id: sf+300,     mount: {IRA: up, IRX: east},   table_rate_deg_s: 300,  duration_s: 60}
  - {id: sf-300,     mount: {IRA: up, IRX: east},   table_rate_deg_s: -300, duration_s: 60}
  - {id: irx-up+300, mount: {IRX: up, IRY: north},  table_rate_deg_s: 300,  duration_s: 60}
  - {id: irx-up-300, mount: {IRX: up, IRY: north},  table_rate_deg_s: -300, duration_s: 60}
  - {id: iry-up+300, mount: {IRY: up, IRA: east},   table_rate_deg_s: 300,  duration_s: 60}
  - {id: iry-up-300, mount: {IRY: up, IRA: east},   table_rate_deg_s: -300, duration_s: 60}
  - {id: pos-up,     mount: {IRA: up,    IRX: east},  duration_s: 120}
  - {id: pos-down,   mount: {IRA: down,  IRX: east},  duration_s: 120}
  - {id: pos-north,  mount: {IRA: north, IRX: east},  duration_s: 120}
  - {id: pos-south,  mount: {IRA: south, IRX: east},  duration_s: 120}
  - {id: pos-east,   mount: {IRA: east,  IRX: north}, duration_s: 120}
  - {id: pos-west,   mount: {IRA: west,  IRX: north}, duration_s: 120}
  - {id: m10+100,    mount: {IRA: up, IRX: east}, temp_C: -10, table_rate_deg_s: 100,  duration_s: 60}
  - {id: m10-100,    mount: {IRA: up, IRX: east}, temp_C: -10, table_rate_deg_s: -100, duration_s: 60}
  - {id: m10-0,      mount: {IRA: up, IRX: east}, temp_C: -10,                         duration_s: 60}
  - {id: p10+100,    mount: {IRA: up, IRX: east}, temp_C: 10,  table_rate_deg_s: 100,  duration_s: 60}
  - {id: p10-100,    mount: {IRA: up, IRX: east}, temp_C: 10,  table_rate_deg_s: -100, duration_s: 60}
  - {id: p10-0,      mount: {IRA: up, IRX: east}, temp_C: 10,                          duration_s: 60}
  - {id: p40+100,    mount: {IRA: up, IRX: east}, temp_C: 40,  table_rate_deg_s: 100,  duration_s: 60}
  - {id: p40-100,    mount: {IRA: up, IRX: east}, temp_C: 40,  table_rate_deg_s: -100, duration_s: 60}
  - {id: p40-0,      mount: {IRA: up, IRX: east}, temp_C: 40,                          duration_s: 60}
  - {id: p60+100,    mount: {IRA: up, IRX: east}, temp_C: 60,  table_rate_deg_s: 100,  duration_s: 60}
  - {id: p60-100,    mount: {IRA: up, IRX: east}, temp_C: 60,  table_rate_deg_s: -100, duration_s: 60}
  - {id: p60-0,      mount: {IRA: up, IRX: east}, temp_C: 60,                          duration_s: 60}
  - {id: ramp-up,    mount: {IRA: up, IRX: east}, temp_C: 15, temp_ramp_C_per_min: 1,  duration_s: 600}
  - {id: ramp-down,  mount: {IRA: up, IRX: east}, temp_C: 25, temp_ramp_C_per_min: -1, duration_s: 600}
  - {id: drift,      mount: {IRA: up, IRX: east}, duration_s: 1800, allan: true}
