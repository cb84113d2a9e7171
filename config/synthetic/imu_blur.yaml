# IMU stress scene: the hand-held walk twice as fast with a 30 ms exposure's motion blur.
#   mmvo_synth --out DIR --frames 600 --config config/synthetic/imu_blur.yaml
synthetic:
  trajectory: {speed_scale: 2.0}
  motion_blur: {enabled: true, exposure_s: 0.03, samples: 7}
  imu:
    gyro_noise_density: 2.4e-4
    accel_noise_density: 1.9e-3
    gyro_random_walk: 2.7e-5
    accel_random_walk: 4.3e-4
