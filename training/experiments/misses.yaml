# Why a claim does not hold where it does not, with the evidence (training/experiments/overview.py
# puts each reason beside its miss on README.md). Keys: the experiment's folder, then the claim
# exactly as the registry states it. Figures are the folders' own (their README.md), unless a
# source is named.

robustness:
  "the agent generalises to every w* >= 5 m/s and every z*, with efficiency > 70 %": >-
    Two kinds of miss. At w* = 7 m/s and z* >= 2000 m, 7 of 20 episodes end with the published
    code's movement error (ground speed below the wind speed) and score as the aircraft lost; those that fly on climb well (time within 80 m 0.98-0.99).
    At z* = 1000 m the 500 m start is half-way up the boundary layer, where the core is weaker and
    narrower (Eq. 3-4: 0.36 w* and R = 56 m, against 0.46 w* and 95 m at z* = 2000 m) and the agent,
    trained at z* = 2000 m only, keeps its circle (eta 0.41). The paper's agent is a DDPG policy;
    this one is paper_scratch (PPO, 64-64).
  "theta is the most sensitive sensor": >-
    A property of the trained policy: at 1 std of noise this agent loses most to v_z noise
    (climb -1.40 m/s) and much less to theta (-0.28), sigma (-0.37) or V and alpha (+0.48, +0.38).
    Its policy leans on v_z, the paper's DDPG agent on theta.
  "theta noise of about 0.65 std brings the climb rate down to the baseline": >-
    Follows from the ranking above: this agent is robust to theta noise (eta 0.48 at 0.65 std,
    3 of 20 episodes ending early).
  "V needs about 1.7 std of noise for the same loss": >-
    This agent hardly uses V (eta 0.76 at 1.7 std, every episode to the time limit); V being the
    least sensitive sensor does hold.
  "u-sensor noise reaches the baseline only at about 7 m/s (the agent averages u over its memory)": >-
    At 7 m/s of u noise the agent still keeps eta 0.35 (17 of 20 episodes to the time limit): it
    relies on u less than the paper's agent, so u noise costs less.

robustness-windy-plume:
  "the agent generalises to every w* >= 5 m/s and every z*, with efficiency > 70 %": >-
    Only z* = 1000 m misses (eta 0.22 at w* 5, 0.64 at w* 7; >= 0.85 at every other z*): the
    start at 500 m is half-way up that boundary layer, where the core is weaker and narrower, and the
    agent, trained at z* = 2000 m, keeps its circle.
  "in weak thermals (w* = 3 m/s) it performs quite poorly": >-
    The air-relative vulture glider holds its height in w* = 3 m/s (climb -0.10 m/s at z* 2000 m)
    and eta, measured against that thermal's own best circle, is 0.70-0.92 at z* >= 1500 m: it
    flies this weak thermal nearly as well as it can be flown. Its climb is low, its efficiency is
    not.
  "theta is the most sensitive sensor": >-
    The agent relies on v_z, not theta: climb at 1 std of noise -0.77 m/s for v_z against +0.64
    for theta (the noise-free climb is +0.69). For an air-relative glider theta carries
    information only through the sheared wind and the plume's lean.
  "V is the least sensitive sensor": >-
    Here alpha and v_z noise hurt most and theta noise least (climb +0.64 m/s at 1 std), so V
    (+0.58) is not the least sensitive.
  "theta noise of about 0.65 std brings the climb rate down to the baseline": >-
    Theta noise costs this agent nothing measurable (eta 0.94 at 0.65 std, every episode to the
    time limit): see the ranking above.
  "V needs about 1.7 std of noise for the same loss": >-
    At 1.7 std of V noise eta is 0.45 +- 0.14, above the 0.1 baseline, with 3 of 20 episodes
    ending early: V noise hurts, but not down to gliding.
  "u-sensor noise reaches the baseline only at about 7 m/s (the agent averages u over its memory)": >-
    Eta stays 0.86 at 7 m/s of u noise: in the air-relative formulation the wind at the glider
    matters through the plume's lean only, so a wrong u costs little.
  "gusts degrade the climb monotonically, to the baseline at about 3 m/s": >-
    The climb does fall monotonically (+0.69 to -1.19 m/s from 0 to 6 m/s of gust std), but at
    3 m/s eta is still 0.36 +- 0.15: an air-relative glider rides gusts better than the paper's
    ground-relative one, and reaches the baseline only at about 4 m/s.

robustness-windy-plume-on-jsbsim:
  "the agent generalises to every w* >= 5 m/s and every z*, with efficiency > 70 %": >-
    The point-mass policies flown untrained on JSBSim lose efficiency to the plant change (eta
    0.80-0.88 at w* 5 and z* >= 2000 m, 0.62-0.67 at w* 7); z* = 1000 m misses as on the point
    mass (0.23-0.34).
  "in weak thermals (w* = 3 m/s) it performs quite poorly": >-
    As on the point mass: eta 0.70-0.81 at z* >= 2000 m, measured against the weak thermal's own
    best circle.
  "theta is the most sensitive sensor": >-
    v_z and alpha noise hurt most (climb -0.79 and -0.51 m/s at 1 std), theta noise hardly
    (+0.34).
  "V is the least sensitive sensor": >-
    On JSBSim V noise hurts more than theta and sigma noise (climb +0.24 against +0.34 and +0.36
    m/s at 1 std, 10 episodes); why the plant change moves V up the ranking was not measured.
  "theta noise of about 0.65 std brings the climb rate down to the baseline": >-
    Theta noise costs little (eta 0.78 at 0.65 std).
  "u-sensor noise reaches the baseline only at about 7 m/s (the agent averages u over its memory)": >-
    Eta stays 0.77 at 7 m/s of u noise, as on the point mass.
  "gusts degrade the climb monotonically, to the baseline at about 3 m/s": >-
    Not monotonic at the low end (climb +0.45, +0.47, +0.42 m/s at 0, 0.5, 1 m/s of gusts: within
    the 10 episodes' noise) and eta 0.31 +- 0.18 at 3 m/s, above the baseline.

robustness-jsbsim:
  "the agent generalises to every w* >= 5 m/s and every z*, with efficiency > 70 %": >-
    Only z* = 1000 m misses (eta -0.28 at w* 5, 0.67 at w* 7; >= 0.72 elsewhere): the shipped
    JSBSim agent, trained at z* = 2000 m, stays in the thermal only 28 % of the time in the
    weaker, narrower core at 500 m.
  "in weak thermals (w* = 3 m/s) it performs quite poorly": >-
    At z* >= 2500 m the JSBSim agent keeps eta 0.68 in w* = 3 m/s, above the 0.5 the test allows;
    at z* 1000-2000 m it does fly poorly (-1.08 to 0.51).
  "theta is the most sensitive sensor": >-
    v_z noise is by far the worst (climb -2.54 m/s at 1 std) and sigma next (-0.24); theta (+0.49)
    hardly matters to this policy.
  "V is the least sensitive sensor": >-
    Theta (+0.49 m/s at 1 std) is less sensitive than V (+0.46): the two are within the noise of
    10 episodes.
  "theta noise of about 0.65 std brings the climb rate down to the baseline": >-
    Eta 0.84 at 0.65 std of theta noise: this policy barely uses theta.
  "V needs about 1.7 std of noise for the same loss": >-
    Eta 0.76 at 1.7 std of V noise.
  "u-sensor noise reaches the baseline only at about 7 m/s (the agent averages u over its memory)": >-
    Eta 0.72 +- 0.11 at 7 m/s of u noise.
  "gusts degrade the climb monotonically, to the baseline at about 3 m/s": >-
    JSBSim's glider, with its inner attitude loop, rides gusts: climb +0.45 m/s at 1.5 m/s of
    gust std and +0.00 to +0.07 at 4-6 m/s, never falling to the baseline; not monotonic above
    2 m/s within 10 episodes' noise.
  "physical gusts hurt more than the same noise on the u sensor": >-
    In the measured direction (climb +0.49 with 3 m/s of u noise, -0.04 with 3 m/s gusts) but not
    by two standard errors (difference +0.53 +- 0.34, 10 episodes).

clusters:
  "one cluster marks the short thermal search at the start of each trajectory": >-
    The paper's reset starts within 50 m of the core and the agent is in the thermal within
    seconds (time within 80 m 0.99), so there is little search to mark: the most start-bound
    cluster of each seed holds 10-13 % of its steps in the first 20 s, against the 50 % the test
    asks, though it appears there in every episode (3 seeds x 4.5e6 s, version 0.2.5).

tracks:
  "the circling radii of the vultures and the agent have a similar average, about 30 m (Fig. 8a, b)": >-
    The radius follows from speed and bank, r = V^2 / (g tan(sigma)): the agent flies 9.3 m/s at
    23 deg of bank (20 m), the reference logs 10.2 m/s at 17 deg (34 m). For the paper's glider
    in this thermal the best steady circle is itself tight: 27 m at 31.5 deg of bank and 12.8 m/s
    (`thermalsoar metrics`, v_opt).
  "the mean V, radius, v_z and bank sigma of vultures and agent are comparable (Fig. 9)": >-
    V and bank are within 1.5x; the radius is not (see above) and neither is the climb (0.43
    against 1.64 m/s): the reference logs climb in real thermals of unknown strength, the agent in
    the paper's w* = 5 m/s thermal from 500 m.

tracks-jsbsim:
  "the circling radii of the vultures and the agent have a similar average, about 30 m (Fig. 8a, b)": >-
    The JSBSim agent circles at 9.2 m/s and 27 deg of bank: r = V^2 / (g tan(sigma)) = 17 m,
    against the reference's 34 m at 10.2 m/s and 17 deg.
  "the mean V, radius, v_z and bank sigma of vultures and agent are comparable (Fig. 9)": >-
    Radius (0.49x), climb (0.31x) and bank (1.60x) are outside the factors: the agent banks
    steeper on a tighter circle, and the reference logs climb in stronger thermals than the
    paper's w* = 5 m/s.

actions-jsbsim:
  "controlling the angle of attack is crucial: bank alone does not soar efficiently in wind": >-
    On JSBSim bank alone soars as well as bank + AoA (eta 0.70 both), but at 2 seeds x 900 s of
    wall clock with version 0.1.0, not at a converged budget: a measurement of the start of
    learning, not yet evidence against the claim. Not rerun yet.

algorithms:
  "DDPG learns to soar": >-
    Measured with version 0.2.0 at 3e6 s and 1 seed, before learning ends: eta -0.48. A rerun at
    5e6 s per job (3 seeds, the batched DDPG flying 5e6 s in 36 minutes on one core) has its first
    seed in: its learning curve at u = 3 m/s rises from -1.18 to +0.52 at 3e6 s and then swings
    (+0.19, -0.21, +0.32), with eta +0.32 at u = 3 and below 0 at u = 5-6 at the end. DDPG learns
    here, unstably; the remaining seeds run next.
  "PPO also learns to soar": >-
    Version 0.2.0's PPO recipe (200-200, SB3's initial action spread) at 3e6 s, 1 seed: eta -0.34;
    that recipe did not converge on the corrected formulation (training/configs/README.md). The
    experiments' PPO recipe (64-64) soars: state-u's nominal agent, eta 0.76 over u = 0..6 at 1e7 s.
  "PPO learns more slowly than DDPG": >-
    Not testable from one seed of each at 3e6 s, where neither had learned; the rerun at equal
    simulated seconds (5e6 s, 3 seeds) is under way.

curriculum-windy-plume:
  "the curriculum is crucial for soaring at different wind speeds": >-
    In the paper's direction (eta 0.91 against 0.72) but not significant with 3 seeds x 4e6 s
    (p = 0.11): one no-curriculum seed lags. In the paper's formulation the same question needed
    5 seeds x 1e7 s (the converged budget) to reach p = 0.013; this physical run is at the older
    budget and has not been rerun yet.
  "(the gain is in strong wind)": >-
    In the paper's direction (eta 0.89 against 0.56 at u = 4-6) but not significant with 3 seeds x
    4e6 s (p = 0.11); see above.

curriculum-windy-plume-on-jsbsim:
  "the curriculum is crucial for soaring at different wind speeds": >-
    The windy-plume policies of 3 seeds x 4e6 s flown on JSBSim: in the paper's direction (eta 0.69
    against 0.55, p = 0.11), not significant at 3 seeds; not rerun at the converged budget yet.
  "(the gain is in strong wind)": >-
    In the paper's direction (0.56 against 0.34 at u = 4-6, p = 0.12); see above.
