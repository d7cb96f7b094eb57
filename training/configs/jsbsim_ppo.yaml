# PPO on the JSBSim plant (vulture-like glider with its attitude-hold loop), the recipe of
# the shipped agent in training/agents/jsbsim_vulture/ (its config.yaml is the exact one:
# one process, minibatch 256, 10 epochs) with the learner retuned for wall-clock on a
# 2-core CPU (configs/README.md). PPO, not the paper's DDPG: on a
# CPU machine an off-policy learner with 200-200 networks manages about 100 env steps/s,
# so an hour buys 3-4e5 s of flight; PPO learns from 20-30x more flight in the same time
# (the paper notes PPO also learns, needing more simulated seconds). Same networks,
# observation and reward terms as the nominal config.
name: jsbsim_ppo
seed: 0
plant: jsbsim
n_envs: 8
# One process per JSBSim env, over both cores (the FDM, 120 steps per decision, is the
# cost). Four envs per process instead cut the learner process's share of the
# inter-process traffic from about 110 to 70 us per env step, under 5 % of a 1.4 ms
# JSBSim step, and measured no faster: SB3's SubprocVecEnv it is.
vec_env: subproc
checkpoint_every: 400000
algorithm:
  name: ppo
  actor: [200, 200]
  critic: [200, 200]
  learning_rate: 3.0e-4
  lr_schedule: linear      # see ppo.yaml
  normalize_reward: true
  batch_size: 1024   # 8 minibatches per rollout: the update costs about a tenth of the rollout
  n_steps: 1024    # per env: 8192 decisions per update
  n_epochs: 5      # the shipped agent: minibatch 256, 10 epochs (a third of the wall-clock time in updates)
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
env:
  glider: vulture
  reward_terms: [climb, center, stability, crash]
  # see sac_fast.yaml: the paper's -1 per second left makes ending the episode cheaper than flying on
  stability_penalty_per_s: 10.0
  # Start 20-80 m from the centre: inside the updraft (R = 94.5 m at 500 m) but off centre,
  # so the agent must centre before it climbs. The paper gives no start distance; it says its
  # agents start "close to, but not within" the thermal and find it after 5-20 s of circling.
  # The env's default, 80-150 m (in the sinking ring outside the updraft), is a search task
  # that no agent or scripted controller here solves; the agents' READMEs evaluate it too.
  start_distance_m: [20, 80]
  # AoA commands within +-20 deg, not the paper's 30: the JSBSim wing is linear only up to
  # 32 deg and the inner loop overshoots an AoA step by up to a third, so commands near 30
  # stall the wing. A first run with 30 locked into a tight stalling circle at the limit
  # (eta -0.25 after 6e5 s). The best circle (AoA 12.2 deg, bank 29.4 deg) is well inside.
  alpha_limit_deg: 20.0
curriculum:
  - {u_min: 0, u_max: 2, steps: 600000}
  - {u_min: 0, u_max: 4, steps: 600000}
  - {u_min: 0, u_max: 6, steps: 2400000}
monitor: {every: 100000, episodes: 10, wind_mps: 3.0}
