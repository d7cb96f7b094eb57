# PPO on the point-mass plant with the paper's nominal glider. Same networks (200-200),
# observation, reward terms and wind curriculum as nominal.yaml (plus a stage to 8 m/s),
# 1.3e7 s of flight (the paper: about 1e7 s), but PPO instead of DDPG: on a CPU machine
# SB3's DDPG/SAC with 200-200 networks learn at about 100 env steps/s.
#
# Learner tuned for wall-clock on a 2-core CPU (scripts/bench_train.py; figures in
# configs/README.md): 128 envs flown as arrays in the learner's process (vec_env batched,
# PointMassVecEnv), 128 steps each per rollout (16,384 decisions), 5 epochs of 4,096-sample
# minibatches: about 10,000 simulated s per wall-clock second end to end, against 2,100
# for the recipe that trained the shipped agent in training/agents/pointmass_air/
# (8 envs x 1024 steps, minibatch 256, 10 epochs; its own config.yaml keeps it). Large
# minibatches are what a CPU computes efficiently (55,000-90,000 sample-epochs/s against
# 28,000 at 256), and per simulated second they learned no slower in one-seed comparison
# runs (configs/README.md).
name: ppo
seed: 0
plant: pointmass
n_envs: 128
vec_env: batched   # PointMassVecEnv: the 128 gliders flown as arrays in the learner's process
checkpoint_every: 400000
algorithm:
  name: ppo
  actor: [200, 200]
  critic: [200, 200]
  learning_rate: 3.0e-4
  lr_schedule: linear      # down to 0 at 1e7 s; with a constant rate the policy kept wandering (eta 0.7 <-> 0.05)
  normalize_reward: true   # crash/instability penalties are 100-1000x a step's reward
  batch_size: 4096   # 4 minibatches per rollout of 128 x 128
  n_steps: 128       # per env; 200 s episodes span rollouts (GAE bootstraps across the cut)
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
env:
  reward_terms: [climb, center, stability, crash]
  stability_penalty_per_s: 10.0  # not the paper's 1 per second: see sac_fast.yaml
  # start 20-80 m from the centre, inside the updraft but off centre (see jsbsim_ppo.yaml)
  start_distance_m: [20, 80]
curriculum:
  - {u_min: 0, u_max: 2, steps: 2000000}
  - {u_min: 0, u_max: 4, steps: 2000000}
  - {u_min: 0, u_max: 6, steps: 6000000}
  # A fourth stage with u up to 8 m/s, so that 6 m/s is inside the training range: after the
  # first three stages the shipped agent climbed at u = 0-4 but looped at u = 6 (eta -0.6,
  # a fifth of the episodes unstable). It was made in two steps: the first three stages
  # (1e7 s, the learning rate decaying to 0 at 1e7 s), then
  # `thermalsoar train --resume RUN --total-steps 13000000` with this stage added, which
  # restarts the linear decay at 23 % of 3e-4. A fresh run of this file decays once over 1.3e7 s.
  - {u_min: 0, u_max: 8, steps: 3000000}
monitor: {every: 200000, episodes: 10, wind_mps: 3.0}
