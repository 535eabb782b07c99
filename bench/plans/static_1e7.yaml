# The Allan end-to-end benchmark run: 10 million samples of a static
# station (100 Hz for 100 000 s). See bench/allan_speed.sh.
gyrocal_plan: 1
name: static drift, 1e7 samples
site: {latitude_deg: -26.18}
sample_rate_hz: 100
T_ref_C: 25
settle_s: 0
stations:
  - {id: drift, mount: {IRA: up, IRX: east}, duration_s: 100000, allan: true}
