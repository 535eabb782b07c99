# Thermal calibration with rates: at each of five chamber temperatures, IRA
# up, the table at +10, -10, +100 and -100 deg/s and at rest; then a ramp up
# and down at rest. The lab's standard thermal plan: it determines every
# scale-factor and bias term except the misalignment, but several of the
# optional terms (asymmetry, the nonlinearity P2/P3) are nearly combinations
# of eps_K and each other at two rate magnitudes, so estimating them when the
# gyro has none costs eps_K much of its precision (see plan check's two
# columns); the fit estimates them only when the data show them.
# Does not determine: misalignment (IRA along the table axis).
gyrocal_plan: 1
name: thermal with rates, 5 temperatures, ramps
site: {latitude_deg: -26.18}
sample_rate_hz: 100
T_ref_C: 25
settle_s: 5
stations:
  - {id: m20+10, mount: {IRA: up, IRX: east}, temp_C: -20, table_rate_deg_s: 10, duration_s: 120}
  - {id: m20-10, mount: {IRA: up, IRX: east}, temp_C: -20, table_rate_deg_s: -10, duration_s: 120}
  - {id: m20+100, mount: {IRA: up, IRX: east}, temp_C: -20, table_rate_deg_s: 100, duration_s: 120}
  - {id: m20-100, mount: {IRA: up, IRX: east}, temp_C: -20, table_rate_deg_s: -100, duration_s: 120}
  - {id: m20-0, mount: {IRA: up, IRX: east}, temp_C: -20, duration_s: 120}
  - {id: p00+10, mount: {IRA: up, IRX: east}, temp_C: 0, table_rate_deg_s: 10, duration_s: 120}
  - {id: p00-10, mount: {IRA: up, IRX: east}, temp_C: 0, table_rate_deg_s: -10, duration_s: 120}
  - {id: p00+100, mount: {IRA: up, IRX: east}, temp_C: 0, table_rate_deg_s: 100, duration_s: 120}
  - {id: p00-100, mount: {IRA: up, IRX: east}, temp_C: 0, table_rate_deg_s: -100, duration_s: 120}
  - {id: p00-0, mount: {IRA: up, IRX: east}, temp_C: 0, duration_s: 120}
  - {id: p25+10, mount: {IRA: up, IRX: east}, temp_C: 25, table_rate_deg_s: 10, duration_s: 120}
  - {id: p25-10, mount: {IRA: up, IRX: east}, temp_C: 25, table_rate_deg_s: -10, duration_s: 120}
  - {id: p25+100, mount: {IRA: up, IRX: east}, temp_C: 25, table_rate_deg_s: 100, duration_s: 120}
  - {id: p25-100, mount: {IRA: up, IRX: east}, temp_C: 25, table_rate_deg_s: -100, duration_s: 120}
  - {id: p25-0, mount: {IRA: up, IRX: east}, temp_C: 25, duration_s: 120}
  - {id: p50+10, mount: {IRA: up, IRX: east}, temp_C: 50, table_rate_deg_s: 10, duration_s: 120}
  - {id: p50-10, mount: {IRA: up, IRX: east}, temp_C: 50, table_rate_deg_s: -10, duration_s: 120}
  - {id: p50+100, mount: {IRA: up, IRX: east}, temp_C: 50, table_rate_deg_s: 100, duration_s: 120}
  - {id: p50-100, mount: {IRA: up, IRX: east}, temp_C: 50, table_rate_deg_s: -100, duration_s: 120}
  - {id: p50-0, mount: {IRA: up, IRX: east}, temp_C: 50, duration_s: 120}
  - {id: p70+10, mount: {IRA: up, IRX: east}, temp_C: 70, table_rate_deg_s: 10, duration_s: 120}
  - {id: p70-10, mount: {IRA: up, IRX: east}, temp_C: 70, table_rate_deg_s: -10, duration_s: 120}
  - {id: p70+100, mount: {IRA: up, IRX: east}, temp_C: 70, table_rate_deg_s: 100, duration_s: 120}
  - {id: p70-100, mount: {IRA: up, IRX: east}, temp_C: 70, table_rate_deg_s: -100, duration_s: 120}
  - {id: p70-0, mount: {IRA: up, IRX: east}, temp_C: 70, duration_s: 120}
  - {id: ramp-up,   mount: {IRA: up, IRX: east}, temp_C: 5,  temp_ramp_C_per_min: 1,  duration_s: 2400}
  - {id: ramp-down, mount: {IRA: up, IRX: east}, temp_C: 45, temp_ramp_C_per_min: -1, duration_s: 2400}
