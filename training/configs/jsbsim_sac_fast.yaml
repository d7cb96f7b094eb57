# SAC on the JSBSim plant (vulture-like glider with its attitude-hold loop): the
# small-budget recipe of sac_fast.yaml on the product's main plant. One env (the learner,
# not JSBSim, is the bottleneck on a small CPU machine).
name: jsbsim_sac_fast
seed: 0
plant: jsbsim
n_envs: 1
checkpoint_every: 40000
algorithm:
  name: sac
  actor: [200, 200]
  critic: [200, 200]
  learning_rate: 5.0e-4
  batch_size: 256
  buffer_size: 400000
  gamma: 0.99
  tau: 0.005
  ent_coef: auto
  train_freq: 1
  gradient_steps: 1
  learning_starts: 5000
env:
  glider: vulture
  reward_terms: [climb, center, stability, crash]
  stability_penalty_per_s: 10.0
curriculum:
  - {u_min: 0, u_max: 2, steps: 80000}
  - {u_min: 0, u_max: 4, steps: 80000}
  - {u_min: 0, u_max: 6, steps: 160000}
monitor: {every: 20000, episodes: 5, wind_mps: 3.0}
