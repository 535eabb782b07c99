# Thermal soak: at each of five chamber temperatures, IRA up, table at
# +100, -100 and 0 deg/s. The stations at each temperature give the bias
# (mean of +/-) and the scale factor (difference) at that temperature.
# Determines: bias_T1, bias_T2 (bias vs. temperature), eps_K_T1 (scale factor
# vs. temperature), with bias and eps_K0.
# Does not determine: bias_Tdot (no ramp), misalignment.
# temp_C is the chamber setpoint; a fit uses the data's measured temp_C.
gyrocal_plan: 1
name: thermal soak, 5 temperatures with rates
site: {latitude_deg: -26.18}
sample_rate_hz: 100
T_ref_C: 25
settle_s: 5
stations:
  - {id: m20+100, mount: {IRA: up, IRX: east}, temp_C: -20, table_rate_deg_s: 100,  duration_s: 60}
  - {id: m20-100, mount: {IRA: up, IRX: east}, temp_C: -20, table_rate_deg_s: -100, duration_s: 60}
  - {id: m20-0,   mount: {IRA: up, IRX: east}, temp_C: -20,                         duration_s: 120}
  - {id: p00+100, mount: {IRA: up, IRX: east}, temp_C: 0,   table_rate_deg_s: 100,  duration_s: 60}
  - {id: p00-100, mount: {IRA: up, IRX: east}, temp_C: 0,   table_rate_deg_s: -100, duration_s: 60}
  - {id: p00-0,   mount: {IRA: up, IRX: east}, temp_C: 0,                           duration_s: 120}
  - {id: p25+100, mount: {IRA: up, IRX: east}, temp_C: 25,  table_rate_deg_s: 100,  duration_s: 60}
  - {id: p25-100, mount: {IRA: up, IRX: east}, temp_C: 25,  table_rate_deg_s: -100, duration_s: 60}
  - {id: p25-0,   mount: {IRA: up, IRX: east}, temp_C: 25,                          duration_s: 120}
  - {id: p45+100, mount: {IRA: up, IRX: east}, temp_C: 45,  table_rate_deg_s: 100,  duration_s: 60}
  - {id: p45-100, mount: {IRA: up, IRX: east}, temp_C: 45,  table_rate_deg_s: -100, duration_s: 60}
  - {id: p45-0,   mount: {IRA: up, IRX: east}, temp_C: 45,                          duration_s: 120}
  - {id: p60+100, mount: {IRA: up, IRX: east}, temp_C: 60,  table_rate_deg_s: 100,  duration_s: 60}
  - {id: p60-100, mount: {IRA: up, IRX: east}, temp_C: 60,  table_rate_deg_s: -100, duration_s: 60}
  - {id: p60-0,   mount: {IRA: up, IRX: east}, temp_C: 60,                          duration_s: 120}
