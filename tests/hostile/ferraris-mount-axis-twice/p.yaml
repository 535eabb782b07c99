# An IMU by the Ferraris method (docs/imu.md): six holds, each case axis up
# and down, then a full turn about each case axis held vertical (by hand
# or on a turntable). The log's station column names the holds and turns;
# each turn's sense comes from the data, the plan gives its size.
gyrocal_plan: 1
sensor: imu
procedure: known_rotations
name: MEMS IMU, Ferraris method
site: {latitude_deg: 48.1, height_m: 520}
sample_rate_hz: 100
nominal: {acc_counts_per_m_s2: 1670.7, rate_counts_per_deg_s: 16.4}
grade: consumer
g_sensitivity: linear       # each gyro's g-terms from the holds (tested)
stations:
  - {id: z_up, mount: {Z: up, X: up}}
  - {id: z_down, mount: {Z: down}}
  - {id: x_up, mount: {X: up}}
  - {id: x_down, mount: {X: down}}
  - {id: y_up, mount: {Y: up}}
  - {id: y_down, mount: {Y: down}}
  - {id: x_rot, rotation: {axis: X, angle_deg: 360}}
  - {id: y_rot, rotation: {axis: Y, angle_deg: 360}}
  - {id: z_rot, rotation: {axis: Z, angle_deg: 360}}
