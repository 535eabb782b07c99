# Benchmark plan: the acceptance campaign at 1 kHz, stretched to 10 000 s
# (10 million samples). Used by bench/fit_speed.sh; not a lab plan.
gyrocal_plan: 1
name: acceptance campaign, 1 kHz, 10000 s
site: {latitude_deg: -26.18}
sample_rate_hz: 1000
T_ref_C: 25
settle_s: 5
stations:
  - {id: sf+1,       mount: {IRA: up, IRX: east},   table_rate_deg_s: 1,    duration_s: 116}
  - {id: sf-1,       mount: {IRA: up, IRX: east},   table_rate_deg_s: -1,   duration_s: 116}
  - {id: sf+10,      mount: {IRA: up, IRX: east},   table_rate_deg_s: 10,   duration_s: 116}
  - {id: sf-10,      mount: {IRA: up, IRX: east},   table_rate_deg_s: -10,  duration_s: 116}
  - {id: sf+100,     mount: {IRA: up, IRX: east},   table_rate_deg_s: 100,  duration_s: 116}
  - {id: sf-100,     mount: {IRA: up, IRX: east},   table_rate_deg_s: -100, duration_s: 116}
  - {id: sf+300,     mount: {IRA: up, IRX: east},   table_rate_deg_s: 300,  duration_s: 116}
  - {id: sf-300,     mount: {IRA: up, IRX: east},   table_rate_deg_s: -300, duration_s: 116}
  - {id: irx-up+300, mount: {IRX: up, IRY: north},  table_rate_deg_s: 300,  duration_s: 116}
  - {id: irx-up-300, mount: {IRX: up, IRY: north},  table_rate_deg_s: -300, duration_s: 116}
  - {id: iry-up+300, mount: {IRY: up, IRA: east},   table_rate_deg_s: 300,  duration_s: 116}
  - {id: iry-up-300, mount: {IRY: up, IRA: east},   table_rate_deg_s: -300, duration_s: 116}
  - {id: pos-up,     mount: {IRA: up,    IRX: east},  duration_s: 233}
  - {id: pos-down,   mount: {IRA: down,  IRX: east},  duration_s: 233}
  - {id: pos-north,  mount: {IRA: north, IRX: east},  duration_s: 233}
  - {id: pos-south,  mount: {IRA: south, IRX: east},  duration_s: 233}
  - {id: pos-east,   mount: {IRA: east,  IRX: north}, duration_s: 233}
  - {id: pos-west,   mount: {IRA: west,  IRX: north}, duration_s: 233}
  - {id: m10+100,    mount: {IRA: up, IRX: east}, temp_C: -10, table_rate_deg_s: 100,  duration_s: 116}
  - {id: m10-100,    mount: {IRA: up, IRX: east}, temp_C: -10, table_rate_deg_s: -100, duration_s: 116}
  - {id: m10-0,      mount: {IRA: up, IRX: east}, temp_C: -10,                         duration_s: 116}
  - {id: p10+100,    mount: {IRA: up, IRX: east}, temp_C: 10,  table_rate_deg_s: 100,  duration_s: 116}
  - {id: p10-100,    mount: {IRA: up, IRX: east}, temp_C: 10,  table_rate_deg_s: -100, duration_s: 116}
  - {id: p10-0,      mount: {IRA: up, IRX: east}, temp_C: 10,                          duration_s: 116}
  - {id: p40+100,    mount: {IRA: up, IRX: east}, temp_C: 40,  table_rate_deg_s: 100,  duration_s: 116}
  - {id: p40-100,    mount: {IRA: up, IRX: east}, temp_C: 40,  table_rate_deg_s: -100, duration_s: 116}
  - {id: p40-0,      mount: {IRA: up, IRX: east}, temp_C: 40,                          duration_s: 116}
  - {id: p60+100,    mount: {IRA: up, IRX: east}, temp_C: 60,  table_rate_deg_s: 100,  duration_s: 116}
  - {id: p60-100,    mount: {IRA: up, IRX: east}, temp_C: 60,  table_rate_deg_s: -100, duration_s: 116}
  - {id: p60-0,      mount: {IRA: up, IRX: east}, temp_C: 60,                          duration_s: 116}
  - {id: ramp-up,    mount: {IRA: up, IRX: east}, temp_C: 15, temp_ramp_C_per_min: 1,  duration_s: 1163}
  - {id: ramp-down,  mount: {IRA: up, IRX: east}, temp_C: 25, temp_ramp_C_per_min: -1, duration_s: 1163}
  - {id: drift,      mount: {IRA: up, IRX: east}, duration_s: 3492, allan: true}
