# Rate-table scale factor: IRA along the table axis (up), rates clockwise and
# counter-clockwise over the range.
# Determines: eps_K0 (scale-factor error), asymmetry (from +/- pairs),
# nonlinearity (from several magnitudes), bias (the mean over +/- pairs).
# Does not determine: misalignment (IRA is along the rotation), temperature
# terms (one temperature).
gyrocal_plan: 1
name: rate-table scale factor, IRA up, CW and CCW
site: {latitude_deg: -26.18}
sample_rate_hz: 100
T_ref_C: 25
settle_s: 5
stations:
  - {id: sf+1,   mount: {IRA: up, IRX: east}, table_rate_deg_s: 1e300,    duration_s: 60}
  - {id: sf-1,   mount: {IRA: up, IRX: east}, table_rate_deg_s: -1,   duration_s: 60}
  - {id: sf+10,  mount: {IRA: up, IRX: east}, table_rate_deg_s: 10,   duration_s: 60}
  - {id: sf-10,  mount: {IRA: up, IRX: east}, table_rate_deg_s: -10,  duration_s: 60}
  - {id: sf+50,  mount: {IRA: up, IRX: east}, table_rate_deg_s: 50,   duration_s: 60}
  - {id: sf-50,  mount: {IRA: up, IRX: east}, table_rate_deg_s: -50,  duration_s: 60}
  - {id: sf+100, mount: {IRA: up, IRX: east}, table_rate_deg_s: 100,  duration_s: 60}
  - {id: sf-100, mount: {IRA: up, IRX: east}, table_rate_deg_s: -100, duration_s: 60}
  - {id: sf+200, mount: {IRA: up, IRX: east}, table_rate_deg_s: 200,  duration_s: 60}
  - {id: sf-200, mount: {IRA: up, IRX: east}, table_rate_deg_s: -200, duration_s: 60}
  - {id: sf+400, mount: {IRA: up, IRX: east}, table_rate_deg_s: 400,  duration_s: 60}
  - {id: sf-400, mount: {IRA: up, IRX: east}, table_rate_deg_s: -400, duration_s: 60}
  - {id: sf0,    mount: {IRA: up, IRX: east},                          duration_s: 60}
