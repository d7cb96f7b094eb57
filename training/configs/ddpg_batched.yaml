# The paper's learner, DDPG with 200-200 networks, on 64 point-mass gliders flown as arrays
# (vec_env batched): every env step brings 64 transitions into the replay buffer and 2
# gradient steps of 256 samples learn from them (one update per 32 decisions instead of
# one per decision as in nominal.yaml, whose single env flies about 100 simulated s per
# wall-clock s). The paper's observation, reward terms and wind curriculum 2 -> 4 -> 6 m/s,
# its formulation ("paper") and reset, 3e6 s per stage as the paper flew.
name: ddpg_batched
seed: 0
plant: pointmass
n_envs: 64
vec_env: batched
checkpoint_every: 1000000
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
  train_freq: 1          # per vector step: 64 transitions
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
  - {u_min: 0, u_max: 2, steps: 3000000}
  - {u_min: 0, u_max: 4, steps: 3000000}
  - {u_min: 0, u_max: 6, steps: 3000000}
monitor: {every: 250000, episodes: 10, wind_mps: 3.0}
