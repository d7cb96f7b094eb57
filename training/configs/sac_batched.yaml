# SAC on 128 batched point-mass gliders: the off-policy learner at the batched env's pace.
# Each vector step adds 128 transitions and makes 2 gradient steps of minibatch 512 (one per
# 64 decisions), with 64-64 networks: the learner's cost per simulated second is a
# fraction of ddpg_batched.yaml's (200-200, one step of 256 per 32 decisions). The paper's
# problem as in quickstart.yaml (its formulation and reset, u in [0, 4]).
name: sac_batched
seed: 0
plant: pointmass
n_envs: 128
vec_env: batched
checkpoint_every: 1000000
algorithm:
  name: sac
  actor: [64, 64]
  critic: [64, 64]
  learning_rate: 1.0e-3
  batch_size: 512
  buffer_size: 1000000
  gamma: 0.99
  tau: 0.005
  ent_coef: auto
  train_freq: 1          # per vector step: 128 transitions
  gradient_steps: 2
  learning_starts: 20000
env:
  dynamics: paper
  reward_terms: [climb, center, stability, crash]
  stability_penalty_per_s: 10.0
  start_shape: square
  start_distance_m: [0, 50]
  start_heading_deg: [-100, 100]
  start_flight_path_deg: 5.0
curriculum:
  - {u_min: 0, u_max: 4, steps: 3000000}
monitor: {every: 250000, episodes: 10, wind_mps: 3.0}
