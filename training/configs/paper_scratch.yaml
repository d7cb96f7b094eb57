# The paper's agent from scratch on the corrected "paper" formulation (the published
# simulator: dchi/dt without 1/cos(gamma), flying on through loops, the movement-error
# ending), from any start heading: the paper's reset otherwise (+-50 m square around the
# centre, 500 m, 15 m/s ground speed, flight path +5 deg), its reward terms and a wind
# curriculum to 8 m/s so that 6 m/s lies inside the training range. The learner is
# quickstart.yaml's (PPO 64-64 starting at an action spread of 0.14, 128 batched envs),
# which soars at u = 3 within 1e6 s; 1.5e7 s took 12 minutes on one core.
#
#     thermalsoar train training/configs/paper_scratch.yaml
#
# Everything it needs is in the repository (no init_from): this is the committed recipe
# of training/agents/paper_scratch.
name: paper_scratch
seed: 0
plant: pointmass
n_envs: 128
vec_env: batched
checkpoint_every: 1000000
algorithm:
  name: ppo
  actor: [64, 64]
  critic: [64, 64]
  learning_rate: 1.0e-3
  lr_schedule: linear
  log_std_init: -2.0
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
  - {u_min: 0, u_max: 2, steps: 2000000}
  - {u_min: 0, u_max: 4, steps: 3000000}
  - {u_min: 0, u_max: 6, steps: 5000000}
  - {u_min: 0, u_max: 8, steps: 5000000}
# A fifth stage of u in [3, 8] (5e6 s more) was tried against the 7 % of episodes at u = 6
# that end early: it gained at u = 3-5 (eta 0.89 / 0.90 / 0.84) and lost at u = 0 (4 % early,
# the weak winds forgotten) and at u = 6 (20 % early), so the shipped agent is this file's.
monitor: {every: 500000, episodes: 10, wind_mps: 6.0}
