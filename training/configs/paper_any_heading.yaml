# The shipped paper agent (training/agents/pointmass_paper) fine-tuned on the corrected
# "paper" formulation (the published simulator: dchi/dt without 1/cos(gamma), flying on
# through loops, the movement-error ending) from any start heading, not only within
# +-100 deg of downwind. The paper's reset otherwise: +-50 m square around the centre,
# 500 m, 15 m/s ground speed, flight path +5 deg. Wind drawn in [0, 7] m/s so that 6 m/s
# lies inside the training range. Chains only through committed files (init_from).
name: paper_any_heading
seed: 21
plant: pointmass
n_envs: 128
vec_env: batched
checkpoint_every: 1000000
algorithm:
  name: ppo
  actor: [200, 200]
  critic: [200, 200]
  learning_rate: 1.0e-4
  lr_schedule: linear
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
  stability_penalty_per_s: 10.0
  start_shape: square
  start_distance_m: [0, 50]
  start_heading_deg: [0, 360]
  start_flight_path_deg: 5.0
curriculum:
  - {u_min: 0, u_max: 7, steps: 20000000}
monitor: {every: 500000, episodes: 10, wind_mps: 6.0}
init_from: training/agents/pointmass_paper/model.zip
