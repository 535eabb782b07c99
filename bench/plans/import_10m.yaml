# Benchmark plan: a rate-table sequence at 1 kHz whose controller log holds
# 10 million rows (with pre-roll, ramps and stops). Used by
# bench/import_speed.sh; not a lab plan.
gyrocal_plan: 1
name: rate table, 1 kHz, import benchmark
site: {latitude_deg: 52.0}
sample_rate_hz: 1000
T_ref_C: 25
settle_s: 5
stations:
  - {id: sf+1,   mount: {IRA: up, IRX: east}, table_rate_deg_s: 1,    duration_s: 670}
  - {id: sf-1,   mount: {IRA: up, IRX: east}, table_rate_deg_s: -1,   duration_s: 670}
  - {id: sf+10,  mount: {IRA: up, IRX: east}, table_rate_deg_s: 10,   duration_s: 670}
  - {id: sf-10,  mount: {IRA: up, IRX: east}, table_rate_deg_s: -10,  duration_s: 670}
  - {id: sf+50,  mount: {IRA: up, IRX: east}, table_rate_deg_s: 50,   duration_s: 670}
  - {id: sf-50,  mount: {IRA: up, IRX: east}, table_rate_deg_s: -50,  duration_s: 670}
  - {id: sf+100, mount: {IRA: up, IRX: east}, table_rate_deg_s: 100,  duration_s: 670}
  - {id: sf-100, mount: {IRA: up, IRX: east}, table_rate_deg_s: -100, duration_s: 670}
  - {id: sf+200, mount: {IRA: up, IRX: east}, table_rate_deg_s: 200,  duration_s: 670}
  - {id: sf-200, mount: {IRA: up, IRX: east}, table_rate_deg_s: -200, duration_s: 670}
  - {id: sf+300, mount: {IRA: up, IRX: east}, table_rate_deg_s: 300,  duration_s: 670}
  - {id: sf-300, mount: {IRA: up, IRX: east}, table_rate_deg_s: -300, duration_s: 670}
  - {id: sf+400, mount: {IRA: up, IRX: east}, table_rate_deg_s: 400,  duration_s: 670}
  - {id: sf-400, mount: {IRA: up, IRX: east}, table_rate_deg_s: -400, duration_s: 670}
  - {id: rest,   mount: {IRA: up, IRX: east}, duration_s: 670}
