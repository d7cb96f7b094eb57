# PPO on the point-mass plant with the paper's nominal glider: the config of the shipped
# agent in training/agents/pointmass_nominal/. Same networks (200-200), observation, reward
# terms and wind curriculum as nominal.yaml (plus a stage to 8 m/s), 1.3e7 s of flight
# (the paper: about 1e7 s), but PPO instead of DDPG: on a CPU machine SB3's DDPG/SAC with
# 200-200 networks learn at about 100 env steps/s, PPO at about 3,000, so 1e7 s takes an
# hour instead of a day.
name: ppo
seed: 0
plant: pointmass
n_envs: 8
vec_env: dummy   # eight point-mass envs in the learner process
checkpoint_every: 400000
algorithm:
  name: ppo
  actor: [200, 200]
  critic: [200, 200]
  learning_rate: 3.0e-4
  lr_schedule: linear      # down to 0 at 1e7 s; with a constant rate the policy kept wandering (eta 0.7 <-> 0.05)
  normalize_reward: true   # crash/instability penalties are 100-1000x a step's reward
  batch_size: 256
  n_steps: 1024
  n_epochs: 10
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
  # first three stages the agent climbed at u = 0-4 but looped at u = 6 (eta -0.6, a fifth
  # of the episodes unstable). The shipped agent was made in two steps: this file without
  # the stage below (1e7 s, the learning rate decaying to 0 at 1e7 s), then
  # `thermalsoar train --resume RUN --total-steps 13000000` with it added, which restarts
  # the linear decay at 23 % of 3e-4. A fresh run of this file decays once over 1.3e7 s.
  - {u_min: 0, u_max: 8, steps: 3000000}
monitor: {every: 200000, episodes: 10, wind_mps: 3.0}
