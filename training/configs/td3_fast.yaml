# A second small-budget variant of the nominal configuration: TD3 (DDPG with twin
# critics, delayed actor updates and target smoothing; the same 200-200 networks and
# observation), a short curriculum (u_max 2 -> 4 -> 6 m/s over 8e4 + 8e4 + 1.4e5 s),
# and terminal penalties raised so that neither a pitch loop nor a crash is ever a
# cheaper way out of an episode than flying on (the paper's -1 per second left and
# -1000 are; see README.md, "A reward pitfall seen here").
name: td3_fast
seed: 0
plant: pointmass
n_envs: 1
checkpoint_every: 40000
algorithm:
  name: td3
  actor: [200, 200]
  critic: [200, 200]
  learning_rate: 1.0e-3
  batch_size: 256
  buffer_size: 400000
  gamma: 0.99
  tau: 0.005
  action_noise: normal
  noise_sigma: 0.1
  policy_delay: 2
  train_freq: 1
  gradient_steps: 1
  learning_starts: 5000
env:
  reward_terms: [climb, center, stability, crash]
  stability_penalty_per_s: 20.0
  crash_penalty: 4000.0
curriculum:
  - {u_min: 0, u_max: 2, steps: 80000}
  - {u_min: 0, u_max: 4, steps: 80000}
  - {u_min: 0, u_max: 6, steps: 140000}
monitor: {every: 10000, episodes: 10, wind_mps: 3.0}
