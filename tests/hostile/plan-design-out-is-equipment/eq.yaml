# A lab's single-axis rate table, for gyrocal plan design (docs/plan-design.md):
# up to 300 deg/s, the fixture takes any position, 10 s to change the rate or
# re-mount, 5 s of settling at each station's start.
gyrocal_equipment: 1
table: {max_rate_deg_s: 300, axes: 1, positions: any, move_s: 10, settle_s: 5}
site: {latitude_deg: -26.18}
