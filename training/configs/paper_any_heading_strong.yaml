# A fine-tune of training/agents/paper_any_heading for strong wind: from any heading it ends
# 11 % of its u = 6 m/s episodes early (300 episodes: 20 movement errors, the ground speed
# falling below the wind's on the upwind leg, and 12 pitch loops), against none at u <= 3.
# Here the same learner first flies u in [3, 7] only, with the early ending priced three times
# higher (P_stab 30 per second left), at half its learning rate, held constant.
# Then a last stage over the full range, u in [0, 7], so that still air is not forgotten.
# Chains only through committed files (init_from); the recipe of
# training/agents/paper_any_heading_strong.
#
# Measured (300 seeded episodes per u = 0..6, any heading; episodes ended early, eta):
#   after 5e6 s of u in [3, 7]:  0/0/0/0/0/7/11,   eta 0.75/0.91/0.91/0.89/0.85/0.78/0.62
#   after 1e7 s of u in [3, 7]: 14/1/2/0/0/0/3,   eta 0.49/0.79/0.83/0.87/0.86/0.82/0.71
#   then 2e6 s of u in [0, 7]:   0/0/0/0/0/1/1,   eta 0.87/0.92/0.90/0.87/0.86/0.82/0.75
# (strong wind learned first, still air forgotten by pitch loops at u = 0, then relearned).
name: paper_any_heading_strong
seed: 22
plant: pointmass
n_envs: 128
vec_env: batched
checkpoint_every: 1000000
algorithm:
  name: ppo
  actor: [200, 200]
  critic: [200, 200]
  learning_rate: 5.0e-5
  lr_schedule: constant
  normalize_reward: true
  batch_size: 4096
  n_steps: 128
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
env:
  dynamics: paper
  reward_terms: [climb, center, stability, crash]
  stability_penalty_per_s: 30.0
  start_shape: square
  start_distance_m: [0, 50]
  start_heading_deg: [0, 360]
  start_flight_path_deg: 5.0
curriculum:
  - {u_min: 3, u_max: 7, steps: 10000000}
  - {u_min: 0, u_max: 7, steps: 2000000}
monitor: {every: 500000, episodes: 30, wind_mps: 6.0}
init_from: training/agents/paper_any_heading/model.zip
