# The paper's nominal configuration (Flato et al. 2024): DDPG, actor and critic with two
# hidden layers of 200, observation {V, v_z, sigma, alpha, theta, u} with 8 frames of
# memory, reward v_z + P_center with the stability and crash penalties, and a curriculum
# u_max = 2 -> 4 -> 6 m/s (u_min = 0).
#
# Stage lengths: the paper flew 3-5e6 simulated seconds per stage (about 1e7 s in all).
# That is days on a small CPU machine, so the stages here are 3e5 s each (1 env step =
# 1 simulated second). Change them in this file, or for one run with
#   thermalsoar train training/configs/nominal.yaml --stage-steps 3000000
# The learning-rate and noise settings are not given in the paper; these are common
# DDPG settings for a task of this size.
name: nominal
seed: 0
plant: pointmass
n_envs: 1
total_steps: null          # null: sum of the stage lengths
checkpoint_every: 50000
algorithm:
  name: ddpg
  actor: [200, 200]
  critic: [200, 200]
  learning_rate: 1.0e-3
  batch_size: 256
  buffer_size: 1000000
  gamma: 0.99
  tau: 0.005
  action_noise: normal
  noise_sigma: 0.2
  train_freq: 1
  gradient_steps: 1
  learning_starts: 5000
env:
  reward_terms: [climb, center, stability, crash]
  memory: 8
curriculum:
  - {u_min: 0, u_max: 2, steps: 300000}
  - {u_min: 0, u_max: 4, steps: 300000}
  - {u_min: 0, u_max: 6, steps: 300000}
monitor: {every: 20000, episodes: 10, wind_mps: 3.0}
