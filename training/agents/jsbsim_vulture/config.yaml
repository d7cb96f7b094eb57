name: jsbsim_sac_fast
seed: 0
plant: jsbsim
n_envs: 1
total_steps: 430000
checkpoint_every: 40000
algorithm:
  name: sac
  learning_rate: 0.0005
  actor:
  - 200
  - 200
  critic:
  - 200
  - 200
  batch_size: 256
  buffer_size: 400000
  gamma: 0.99
  tau: 0.005
  action_noise: normal
  noise_sigma: 0.1
  train_freq: 1
  gradient_steps: 1
  learning_starts: 5000
  ent_coef: auto
  policy_delay: 2
  n_steps: 2048
  n_epochs: 10
  device: cpu
env:
  glider: vulture
  reward_terms:
  - climb
  - center
  - stability
  - crash
  stability_penalty_per_s: 10.0
curriculum:
- u_min: 0.0
  u_max: 2.0
  steps: 80000
  gate: null
  start_distance_m: null
- u_min: 0.0
  u_max: 4.0
  steps: 80000
  gate: null
  start_distance_m: null
- u_min: 0.0
  u_max: 6.0
  steps: 160000
  gate: null
  start_distance_m: null
monitor:
  every: 20000
  episodes: 5
  wind_mps: 3.0
  seed: 12345
