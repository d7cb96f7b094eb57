"""The paper's experiments, one command each: ``thermalsoar experiment NAME``.

Each experiment (Flato et al. 2024, Figs. 4-6 and the text around them) is a set of
variants of one base config, trained for a wall-clock budget with K seeds each, evaluated
on the paper's protocol with fixed seeds, and reported beside the paper's claims.

- :mod:`.registry`: what an experiment is (variants as overrides of a base config, the
  evaluation, the claims) and how a variant becomes a validated training config;
- :mod:`.catalogue`: every registered experiment by name (above the modules defining them);
- :mod:`.paper` and :mod:`.robustness`: the experiments themselves;
- :mod:`.interpretation`: the clusters experiment (Fig. 7), analysed by :mod:`.clusters`
  (hidden-layer activations, k-means, labels over theta) and drawn by :mod:`.cluster_plots`;
- :mod:`.claims`: measured quantities with their standard errors, and the tests of claims;
- :mod:`.curve`: the learning-curve callback (episode length, time within 80 m, eta);
- :mod:`.job`: one variant and seed: train (or resume), then evaluate, then result.json;
- :mod:`.runner`: plans the jobs, skipping finished ones, and collects their results;
- :mod:`.engine`: where jobs run: Ray Tune trials (locally or on a cluster) or a process pool;
- :mod:`.report`: results.json, results.csv, curves.csv and README.md;
- :mod:`.policies`: each trained job's final policy as ONNX, in ``policies/`` beside the results;
- :mod:`.plots`: the figures, in the style of the paper's (:mod:`.plot_style`: what they share);
- :mod:`.overview`: ``training/experiments/README.md``, every claim of every experiment;
- :mod:`.cli`: the ``experiment`` subcommand;
- :mod:`.space`, :mod:`.sweep` and :mod:`.sweep_report`: ``thermalsoar sweep``, hyperparameter
  search on the same jobs and fan-out.
"""
