# An IMU calibrated without a rate table (docs/imu.md): hold it still for
# the initial interval, then turn it by hand through 36 or more poses, each
# held still for a few seconds, facing every axis up and down. The poses are
# found in the data; the plan gives the site and the detector's settings.
gyrocal_plan: 1
sensor: imu
procedure: free_rotation
name: MEMS IMU, hand session, 36 poses
site: {latitude_deg: 48.1, gravity_m_s2: 1}
sample_rate_hz: 100
initial_static_s: 30        # the first still interval, for the detector's unit and the gyros' noise
static: {min_s: 1, window_s: 1}  # a pose counts when still for min_s after the window's half at each end
# A 16-bit part: 16384 counts per g (1670.7 per m/s^2), 16.4 counts per deg/s.
nominal: {acc_counts_per_m_s2: 1670.7, rate_counts_per_deg_s: 16.4}
grade: consumer
g_sensitivity: linear       # the gyros' g-terms are tested on the poses
# What plan check assumes of a session (poses, each pose's length, a turn's peak rate).
session: {poses: 36, pose_s: 4, rotation_deg_s: 200}
