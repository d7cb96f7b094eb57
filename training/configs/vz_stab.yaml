# Reward-shaping variant of the paper (its Fig. 4): reward = v_z + P_stab.
# As in the paper this protocol draws u from [2.5, 3.5] m/s without a curriculum; all
# else is the nominal configuration. 3e5 s by default (the paper trained for longer);
# override with --total-steps / --stage-steps.
name: vz_stab
seed: 0
plant: pointmass
n_envs: 1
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
  reward_terms: [climb, stability]
curriculum:
  - {u_min: 2.5, u_max: 3.5, steps: 300000}
monitor: {every: 20000, episodes: 10, wind_mps: 3.0}
