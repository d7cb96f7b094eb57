# The nominal configuration on the JSBSim plant (vulture-like glider with its attitude
# hold loop). JSBSim steps at 120 Hz inside each 1 s decision, so an env step costs
# about 100x the point-mass one; two parallel envs use both cores. Stage lengths as in
# nominal.yaml (the paper used 3-5e6 s per stage); shorten with --stage-steps.
name: jsbsim
seed: 0
plant: jsbsim
n_envs: 2
checkpoint_every: 50000
algorithm:
  name: ddpg
  actor: [200, 200]
  critic: [200, 200]
  learning_rate: 1.0e-3
  batch_size: 256
  buffer_size: 1000000
  action_noise: normal
  noise_sigma: 0.2
  learning_starts: 5000
env:
  glider: vulture
  reward_terms: [climb, center, stability, crash]
curriculum:
  - {u_min: 0, u_max: 2, steps: 300000}
  - {u_min: 0, u_max: 4, steps: 300000}
  - {u_min: 0, u_max: 6, steps: 300000}
monitor: {every: 20000, episodes: 5, wind_mps: 3.0}
