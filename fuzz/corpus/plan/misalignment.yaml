# Input-axis misalignment: IRA perpendicular to the table axis.
#   IRX up: the output is +sin(theta_y) * w_tab (plus Earth rate and bias),
#   IRY up: the output is -sin(theta_x) * cos(theta_y) * w_tab,
# so high table rates in both directions separate theta from the bias.
# Determines: theta_x, theta_y (and bias, from the +/- pairs).
# Does not determine: scale factor (the input is ~0), temperature terms.
gyrocal_plan: 1
name: misalignment, IRX up then IRY up
site: {latitude_deg: -26.18}
sample_rate_hz: 100
T_ref_C: 25
settle_s: 5
stations:
  - {id: irx-up+300, mount: {IRX: up, IRY: north}, table_rate_deg_s: 300,  duration_s: 60}
  - {id: irx-up-300, mount: {IRX: up, IRY: north}, table_rate_deg_s: -300, duration_s: 60}
  - {id: iry-up+300, mount: {IRY: up, IRA: east},  table_rate_deg_s: 300,  duration_s: 60}
  - {id: iry-up-300, mount: {IRY: up, IRA: east},  table_rate_deg_s: -300, duration_s: 60}
