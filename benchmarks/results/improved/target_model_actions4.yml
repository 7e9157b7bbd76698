# The target problem: four unplayed actions per replayed state instead of one (issue #17, 2026-12-22 twelfth
# session). The target problem's action gap is the smallest of the four (at most 3.5e-4 per step, TUNING.md §2), and
# model_actions (Bellman targets of K actions drawn uniformly from U, stepped by the problem's model; model-based)
# moved its preset's IQM over seeds 0-4 from -1.531 to -1.166 with K = 1 (target_model_actions.yml). K = 4 (one of
# the Zoo sampler's values, never run on this problem) gives each replayed state four times the signal in u, at
# about twice the cost of an update (a batch of 128 states, each with 1 + 4 targets). Candidate, on top of the
# target problem's preset (NAF, keep_best_greedy + noise_greedy_every 5 + model_actions 1; hyperparams/improved/
# naf.yml):
#   ma4: --torch-compile --conf-file hyperparams/improved/naf.yml --hyperparams model_actions:4
# Screen: seeds 0 and 1, 1000 episodes, one core and one CSV per seed (tma4_ma4_seed<N>.csv; tma4_ma4.csv is their
# concatenation), e.g.
#   python -m sb3_bnaf.benchmark --workers 1 --algos naf --envs sb3_bnaf/TargetProblem-v0 --seeds 0 --torch-compile \
#       --conf-file hyperparams/improved/naf.yml --hyperparams model_actions:4 \
#       --csv benchmarks/results/improved/tma4_ma4_seed0.csv --runs-dir benchmarks/runs/improved/tma4_ma4_seed0
# The rule, written and committed before either run started. The preset (tma_ma1.csv) on seeds 0-1: -0.251,
# -1.024 (mean -0.637); on seeds 0-4 IQM -1.166.
# * Screen: it goes on to seeds 2-4 if its mean final greedy return (episode 1000, the deployed copy) over seeds 0-1
#   is above -0.637.
# * Choice (seeds 0-4): it becomes the target problem's preset if its IQM over seeds 0-4 is above -1.166; then
#   seeds 5-9, once.
# Screen result (2026-12-22, the 2-core AMD EPYC VM (Zen 3, AVX2), one core per run; episode 1000, the deployed
# copy): seed 0 -1.560 (TV 11.1; the preset's -0.251), seed 1 -0.813 (TV 10.0; the preset's -1.024), mean -1.186
# against the preset's -0.637: it fails, and seeds 2-4 are not run. A run took 24-28 minutes, against about 11 for
# the preset (each update steps 128 x 4 model transitions, RK4 with 10 sub-steps).
# Report:
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/target_model_actions4.yml \
#       --seeds 0,1 --only naf:sb3_bnaf/TargetProblem-v0 --out docs/benchmark/screening/target_model_actions4/TARGET_MODEL_ACTIONS4.md
preset:
  csv: tma_ma1.csv
  settings: "the target problem's preset: hyperparams/improved/naf.yml (keep_best_greedy, noise_greedy_every 5, model_actions 1)"
ma4:
  csv: tma4_ma4.csv
  settings: "the preset with model_actions: 4"
