name: jsbsim_anchored
seed: 0
plant: jsbsim
n_envs: 8
vec_env: dummy
total_steps: null
checkpoint_every: 200000
algorithm:
  name: ppo
  learning_rate: 0.0001
  lr_schedule: linear
  normalize_reward: true
  actor:
  - 200
  - 200
  critic:
  - 200
  - 200
  batch_size: 256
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
  n_steps: 1024
  n_epochs: 10
  gae_lambda: 0.95
  clip_range: 0.2
  device: cpu
env:
  glider: vulture
  thermal_drift: anchored
  reward_terms:
  - climb
  - center
  - stability
  - crash
  stability_penalty_per_s: 10.0
  start_distance_m:
  - 20
  - 80
  alpha_limit_deg: 20.0
curriculum:
- u_min: 0.0
  u_max: 2.0
  steps: 200000
  gate: null
  start_distance_m: null
- u_min: 0.0
  u_max: 4.0
  steps: 300000
  gate: null
  start_distance_m: null
- u_min: 0.0
  u_max: 6.0
  steps: 1000000
  gate: null
  start_distance_m: null
monitor:
  every: 100000
  episodes: 10
  wind_mps: 3.0
  seed: 12345
init_from: training/agents/jsbsim_vulture/model.zip
