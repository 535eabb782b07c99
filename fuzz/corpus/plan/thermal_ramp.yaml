# Thermal ramp, static, IRA up: the chamber ramps up at +1 degC/min and back
# down at -1 degC/min over the same range. Up and down ramps pass the same
# temperatures with opposite dT/dt, which separates bias_Tdot from the
# temperature terms bias_T1/bias_T2.
# Determines: bias_Tdot (with bias_T1, bias_T2 over the ramped range).
# Does not determine: scale-factor terms (no rate), misalignment.
gyrocal_plan: 1
name: thermal ramp up and down, static
site: {latitude_deg: -26.18}
sample_rate_hz: 100
T_ref_C: 25
settle_s: 5
stations:
  - {id: ramp-up,   mount: {IRA: up, IRX: east}, temp_C: 5,  temp_ramp_C_per_min: 1,  duration_s: 2400}
  - {id: ramp-down, mount: {IRA: up, IRX: east}, temp_C: 45, temp_ramp_C_per_min: -1, duration_s: 2400}
