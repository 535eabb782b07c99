# Thermal calibration of a navigation-grade FOG in a chamber: five soaks
# from -40 to +70 degC, each a 30 min dwell at rest and rate stations at
# +/-10 and +/-100 deg/s (IRA up), with 1 degC/min ramps between them. The
# plan's temperatures are the chamber's; the gyro's own follows them with
# its thermal lag. The log's temp_C is the chamber's (temperature.source),
# so the fit estimates the lag (thermal_lag_s) with the temperature terms
# (docs/fit.md "The thermal lag"). Does not determine: misalignment (IRA
# along the table axis).
gyrocal_plan: 1
name: chamber thermal, 5 soaks -40..+70 degC with rates, 1 degC/min ramps
site: {latitude_deg: 48.1}
sample_rate_hz: 10
T_ref_C: 25
settle_s: 5
grade: navigation
temperature: {source: chamber}
stations:
  - {id: m40-dwell, mount: {IRA: up, IRX: east}, temp_C: -40, duration_s: 1800}
  - {id: m40+10, mount: {IRA: up, IRX: east}, temp_C: -40, table_rate_deg_s: 10, duration_s: 120}
  - {id: m40-10, mount: {IRA: up, IRX: east}, temp_C: -40, table_rate_deg_s: -10, duration_s: 120}
  - {id: m40+100, mount: {IRA: up, IRX: east}, temp_C: -40, table_rate_deg_s: 100, duration_s: 120}
  - {id: m40-100, mount: {IRA: up, IRX: east}, temp_C: -40, table_rate_deg_s: -100, duration_s: 120}
  - {id: ramp-m40, mount: {IRA: up, IRX: east}, temp_C: -40, temp_ramp_C_per_min: 1, duration_s: 1800}
  - {id: m10-dwell, mount: {IRA: up, IRX: east}, temp_C: -10, duration_s: 1800}
  - {id: m10+10, mount: {IRA: up, IRX: east}, temp_C: -10, table_rate_deg_s: 10, duration_s: 120}
  - {id: m10-10, mount: {IRA: up, IRX: east}, temp_C: -10, table_rate_deg_s: -10, duration_s: 120}
  - {id: m10+100, mount: {IRA: up, IRX: east}, temp_C: -10, table_rate_deg_s: 100, duration_s: 120}
  - {id: m10-100, mount: {IRA: up, IRX: east}, temp_C: -10, table_rate_deg_s: -100, duration_s: 120}
  - {id: ramp-m10, mount: {IRA: up, IRX: east}, temp_C: -10, temp_ramp_C_per_min: 1, duration_s: 1800}
  - {id: p20-dwell, mount: {IRA: up, IRX: east}, temp_C: 20, duration_s: 1800}
  - {id: p20+10, mount: {IRA: up, IRX: east}, temp_C: 20, table_rate_deg_s: 10, duration_s: 120}
  - {id: p20-10, mount: {IRA: up, IRX: east}, temp_C: 20, table_rate_deg_s: -10, duration_s: 120}
  - {id: p20+100, mount: {IRA: up, IRX: east}, temp_C: 20, table_rate_deg_s: 100, duration_s: 120}
  - {id: p20-100, mount: {IRA: up, IRX: east}, temp_C: 20, table_rate_deg_s: -100, duration_s: 120}
  - {id: ramp-p20, mount: {IRA: up, IRX: east}, temp_C: 20, temp_ramp_C_per_min: 1, duration_s: 1500}
  - {id: p45-dwell, mount: {IRA: up, IRX: east}, temp_C: 45, duration_s: 1800}
  - {id: p45+10, mount: {IRA: up, IRX: east}, temp_C: 45, table_rate_deg_s: 10, duration_s: 120}
  - {id: p45-10, mount: {IRA: up, IRX: east}, temp_C: 45, table_rate_deg_s: -10, duration_s: 120}
  - {id: p45+100, mount: {IRA: up, IRX: east}, temp_C: 45, table_rate_deg_s: 100, duration_s: 120}
  - {id: p45-100, mount: {IRA: up, IRX: east}, temp_C: 45, table_rate_deg_s: -100, duration_s: 120}
  - {id: ramp-p45, mount: {IRA: up, IRX: east}, temp_C: 45, temp_ramp_C_per_min: 1, duration_s: 1500}
  - {id: p70-dwell, mount: {IRA: up, IRX: east}, temp_C: 70, duration_s: 1800}
  - {id: p70+10, mount: {IRA: up, IRX: east}, temp_C: 70, table_rate_deg_s: 10, duration_s: 120}
  - {id: p70-10, mount: {IRA: up, IRX: east}, temp_C: 70, table_rate_deg_s: -10, duration_s: 120}
  - {id: p70+100, mount: {IRA: up, IRX: east}, temp_C: 70, table_rate_deg_s: 100, duration_s: 120}
  - {id: p70-100, mount: {IRA: up, IRX: east}, temp_C: 70, table_rate_deg_s: -100, duration_s: 120}
