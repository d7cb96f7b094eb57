# PPO on the JSBSim plant (vulture-like glider with its attitude-hold loop), the config of
# the shipped agent in training/agents/jsbsim_vulture/. PPO, not the paper's DDPG: on a
# CPU machine an off-policy learner with 200-200 networks manages about 100 env steps/s,
# so an hour buys 3-4e5 s of flight; PPO learns from 20-30x more flight in the same time
# (the paper notes PPO also learns, needing more simulated seconds). Same networks,
# observation and reward terms as the nominal config.
name: jsbsim_ppo
seed: 0
plant: jsbsim
n_envs: 8
vec_env: dummy   # the learner and eight JSBSim instances share one core; the other trains the point-mass agent
checkpoint_every: 200000
algorithm:
  name: ppo
  actor: [200, 200]
  critic: [200, 200]
  learning_rate: 3.0e-4
  batch_size: 256
  n_steps: 512     # per env: 4096 decisions per update
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
env:
  glider: vulture
  reward_terms: [climb, center, stability, crash]
  # see sac_fast.yaml: the paper's -1 per second left makes ending the episode cheaper than flying on
  stability_penalty_per_s: 10.0
  # start near the centre, inside the updraft (R = 94.5 m at 500 m), as the paper's agents
  # start "close to, but not within" it; the env's default 80-150 m (outside the updraft,
  # in the sinking ring) is a harder search task, evaluated separately
  start_distance_m: [20, 80]
curriculum:
  - {u_min: 0, u_max: 2, steps: 600000}
  - {u_min: 0, u_max: 4, steps: 600000}
  - {u_min: 0, u_max: 6, steps: 3000000}
monitor: {every: 100000, episodes: 10, wind_mps: 3.0}
