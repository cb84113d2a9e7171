# IMU stress scene: yaw bursts of 360 deg/s peak (a 72 deg turn in 0.4 s, then back 4 s later)
# every 4 s from t = 3 s, with the motion blur of a 10 ms exposure.
#   mmvo_synth --out DIR --frames 600 --config config/synthetic/imu_fast_rotation.yaml
synthetic:
  trajectory:
    rotation_bursts: {period_s: 4.0, first_s: 3.0, duration_s: 0.4, peak_deg_s: 360.0}
  motion_blur: {enabled: true, exposure_s: 0.01, samples: 7}
  imu:
    gyro_noise_density: 2.4e-4
    accel_noise_density: 1.9e-3
    gyro_random_walk: 2.7e-5
    accel_random_walk: 4.3e-4
