# A MEMS IMU's gyro triad: the 12 static positions of triad_12_position.yaml
# in the morning's log, and the noise from a separate overnight static log
# (10 h, Z up, X north). The station with `data:` reads its own file
# (relative to this plan's folder, or given as a second --data of that file
# name): its samples give the noise terms N, B and K; the other stations
# come from the main --data log. Logged at 10 Hz: the overnight log is
# 360000 rows.
# Determines, per gyro: the bias and the linear g-terms; N, B and K.
gyrocal_plan: 1
sensor: triad
name: MEMS triad, 12 positions and an overnight Allan log
site: {latitude_deg: 45.0}
sample_rate_hz: 10
T_ref_C: 25
settle_s: 2
grade: consumer
g_sensitivity: linear
stations:
  - {id: x-up-north, mount: {X: up, Y: north}, duration_s: 60}
  - {id: x-up-south, mount: {X: up, Y: south}, duration_s: 60}
  - {id: x-down-north, mount: {X: down, Y: north}, duration_s: 60}
  - {id: x-down-south, mount: {X: down, Y: south}, duration_s: 60}
  - {id: y-up-north, mount: {Y: up, Z: north}, duration_s: 60}
  - {id: y-up-south, mount: {Y: up, Z: south}, duration_s: 60}
  - {id: y-down-north, mount: {Y: down, Z: north}, duration_s: 60}
  - {id: y-down-south, mount: {Y: down, Z: south}, duration_s: 60}
  - {id: z-up-north, mount: {Z: up, X: north}, duration_s: 60}
  - {id: z-up-south, mount: {Z: up, X: south}, duration_s: 60}
  - {id: z-down-north, mount: {Z: down, X: north}, duration_s: 60}
  - {id: z-down-south, mount: {Z: down, X: south}, duration_s: 60}
  - {id: overnight, mount: {Z: up, X: north}, duration_s: 36000, allan: true, data: overnight.csv}
