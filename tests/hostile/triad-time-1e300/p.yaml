gyrocal_plan: 1
sensor: triad
name: three turns of a triad, one about each gyro
site: {latitude_deg: 45}
sample_rate_hz: 10
T_ref_C: 25
settle_s: 0
stations:
  - {id: x, mount: {X: up, Y: north}, table_rate_deg_s: 10, duration_s: 2}
  - {id: y, mount: {Y: up, Z: north}, table_rate_deg_s: 10, duration_s: 2}
  - {id: z, mount: {Z: up, X: north}, table_rate_deg_s: 10, duration_s: 2}
