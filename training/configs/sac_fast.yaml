# A sample-efficient variant of the nominal configuration for small CPU budgets: SAC
# instead of DDPG (same 200-200 networks, observation and reward terms), a short curriculum
# (u_max 2 -> 4 -> 6 m/s over 8e4 + 8e4 + 1.6e5 s). This is the config that trained the
# shipped agent in training/agents/pointmass_air/ (about an hour on 2 CPU cores);
# the paper-faithful config is nominal.yaml. One deliberate change to the reward below.
name: sac_fast
seed: 0
plant: pointmass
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
  reward_terms: [climb, center, stability, crash]
  # The paper's P_stab is -1 per second left. Early in training the glider is 80-250 m
  # from the centre, so P_center alone costs 2-5 per second and ending the episode in a
  # pitch loop is the cheaper option: a first run of this config learned exactly that
  # (stable-flight fraction 0 after 3e4 s). 10 per second makes staying in the air
  # always pay while d < 450 m.
  stability_penalty_per_s: 10.0
curriculum:
  - {u_min: 0, u_max: 2, steps: 80000}
  - {u_min: 0, u_max: 4, steps: 80000}
  - {u_min: 0, u_max: 6, steps: 160000}
monitor: {every: 10000, episodes: 10, wind_mps: 3.0}
