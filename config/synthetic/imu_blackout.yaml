# IMU stress scene: a 1 s black-out (colour and depth) in the middle of a hand-held walk.
#   mmvo_synth --out DIR --frames 600 --config config/synthetic/imu_blackout.yaml
synthetic:
  black_frames: ["300-329"]
  black_frames_zero_depth: true
  imu:
    # D435i-like (BMI055) white noise and bias random walk [rad/s/sqrt(Hz), m/s^2/sqrt(Hz),
    # rad/s^2/sqrt(Hz), m/s^3/sqrt(Hz)].
    gyro_noise_density: 2.4e-4
    accel_noise_density: 1.9e-3
    gyro_random_walk: 2.7e-5
    accel_random_walk: 4.3e-4
