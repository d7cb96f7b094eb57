name: plume_jsbsim_calm
seed: 0
plant: jsbsim
n_envs: 8
vec_env: subproc
total_steps: null
checkpoint_every: 50000
algorithm:
  name: ppo
  learning_rate: 5.0e-05
  lr_schedule: constant
  normalize_reward: true
  actor:
  - 64
  - 64
  critic:
  - 64
  - 64
  batch_size: 1024
  buffer_size: 1000000
  gamma: 0.99
  tau: 0.005
  action_noise: normal
  noise_sigma: 0.1
  train_freq: 1
  gradient_steps: 1
  learning_starts: 1000
  ent_coef: 0.0
  policy_delay: 2
  n_steps: 512
  n_epochs: 5
  gae_lambda: 0.95
  clip_range: 0.2
  log_std_init: 0.0
  device: cpu
env:
  glider: vulture
  thermal_drift: mountain
  wind_profile: power
  wind_profile_exponent: 0.14285714285714285
  wind_ref_height_m: 500.0
  w_star_mps: 5.0
  z_star_m: 2000.0
  alpha_limit_deg: 20.0
  reward_terms:
  - climb
  - center
  - stability
  - crash
  stability_penalty_per_s: 10.0
  start_shape: square
  start_distance_m:
  - 0
  - 50
  start_heading_deg:
  - 0
  - 360
  start_flight_path_deg: 5.0
curriculum:
- u_min: 0.0
  u_max: 2.0
  steps: 225000
  gate: null
  start_distance_m: null
monitor:
  every: 50000
  episodes: 10
  wind_mps: 0.0
  seed: 12345
init_from: training/agents/plume_jsbsim/stage1_best_model.zip
init_action_std: null
residual: null
