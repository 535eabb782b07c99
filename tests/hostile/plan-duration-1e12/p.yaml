# Long static drift run, IRA up, constant temperature: the Allan-variance
# analysis (IEEE 952 Annex C) of this station gives the noise terms.
# Determines: Q, N, B, K, R and a Gauss-Markov term (sigma_M, T_c), each over
# the tau range the run supports (up to about a tenth of its length for a
# useful confidence).
# Does not determine: any scale-factor, misalignment or temperature term.
gyrocal_plan: 1
name: static drift, 10 h
site: {latitude_deg: -26.18}
sample_rate_hz: 100
T_ref_C: 25
settle_s: 60
stations:
  - {id: drift, mount: {IRA: up, IRX: east}, duration_s: 1e12, allan: true}
