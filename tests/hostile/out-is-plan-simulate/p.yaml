# Six-position static test: IA up, down, north, south, east, west.
# The Earth-rate projections cancel in opposite pairs (up/down, north/south,
# east/west), so the mean of each pair is the bias; the differences check the
# Earth rate (2 Omega_E sin(lat) for up/down, 2 Omega_E cos(lat) for
# north/south, 0 for east/west) and so the scale factor at Earth rate.
# Determines: bias. Weakly: theta (through the horizontal Earth rate).
# Does not determine: the scale factor well (15 deg/h inputs), temperature terms.
gyrocal_plan: 1
name: six-position Earth-rate
site: {latitude_deg: -26.18}
sample_rate_hz: 100
T_ref_C: 25
settle_s: 10
stations:
  - {id: pos-up,    mount: {IRA: up,    IRX: east},  duration_s: 600}
  - {id: pos-down,  mount: {IRA: down,  IRX: east},  duration_s: 600}
  - {id: pos-north, mount: {IRA: north, IRX: east},  duration_s: 600}
  - {id: pos-south, mount: {IRA: south, IRX: east},  duration_s: 600}
  - {id: pos-east,  mount: {IRA: east,  IRX: north}, duration_s: 600}
  - {id: pos-west,  mount: {IRA: west,  IRX: north}, duration_s: 600}
