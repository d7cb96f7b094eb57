# search_residual.yaml trained in a field of thermals (3 per km^2, as the field task is
# evaluated; the env's field defaults otherwise: at least 300 m apart, w* 3-7 m/s, each
# growing 2 min, mature 5-15 min, decaying 3 min), for the field task's 30 minutes of flight: the correction can learn when to stay
# in a thermal, when to leave it and how to cruise, on top of the controller's own rules.
# gamma 0.995 (a horizon of about 200 s): leaving a thermal too early is paid for minutes
# later. The rest as search_residual.yaml.
name: search_residual_field
seed: 3
plant: pointmass
n_envs: 128
vec_env: batched
checkpoint_every: 1000000
residual: {base: ardusoar, scale: 1.0, action_std: 0.2}
algorithm:
  name: ppo
  actor: [128, 128]
  critic: [128, 128]
  learning_rate: 3.0e-4
  lr_schedule: linear
  normalize_reward: true
  batch_size: 4096
  n_steps: 256
  n_epochs: 5
  gamma: 0.995
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
env:
  glider: vulture
  dynamics: air
  thermals: field
  field_density_per_km2: 3.0
  episode_s: 1800.0
  reward_terms: [climb, stability, crash]
  stability_penalty_per_s: 10.0
  alpha_limit_deg: 20.0
curriculum:
  - {u_min: 0, u_max: 6, steps: 12000000}
monitor: {every: 1000000, episodes: 6, wind_mps: 3.0}
