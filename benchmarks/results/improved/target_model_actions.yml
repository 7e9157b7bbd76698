# The target problem: Bellman targets of unplayed actions under the selection (issue #17, 2026-12-21 eighth
# session). The target problem's action gap is the smallest of the four (the advantage of Q* at most 3.5e-4 per
# step, TUNING.md §2): replayed actions that differ by thousandths late in training do not shape Q in u there.
# model_actions (OPTIONS.md) gives every replayed state K actions drawn uniformly from U, stepped by the problem's
# model, with the same Bellman loss. On Van der Pol, on top of that problem's preset, it moved the screen's seeds
# 0-1 from -0.072, -0.137 to -0.042, -0.047 (vdp_model_actions.yml), registered and run earlier this session.
# Candidate, on top of the target problem's preset (NAF, keep_best_greedy + noise_greedy_every 5; hyperparams/
# improved/naf.yml), model-based as model_actions is:
#   ma1: --torch-compile --conf-file hyperparams/improved/naf.yml --hyperparams model_actions:1
# Screen: seeds 0 and 1, 1000 episodes, one core and one CSV per seed (tma_ma1_seed<N>.csv; tma_ma1.csv is their
# concatenation):
#   python -m sb3_bnaf.benchmark --workers 1 --algos naf --envs sb3_bnaf/TargetProblem-v0 --seeds 0 --torch-compile \
#       --conf-file hyperparams/improved/naf.yml --hyperparams model_actions:1 \
#       --csv benchmarks/results/improved/tma_ma1_seed0.csv --runs-dir benchmarks/runs/improved/tma_ma1_seed0
# The rule, written before any of these runs started. The preset on seeds 0-1: -1.119, -1.883 (mean -1.501); on
# seeds 0-4 IQM -1.531.
# * Screen: it goes on to seeds 2-4 if its mean final greedy return (episode 1000, the deployed copy) over seeds 0-1
#   is above -1.501.
# * Choice (seeds 0-4): it becomes the target problem's preset if its IQM over seeds 0-4 is above -1.531. Then
#   seeds 5-9, once.
# Its two seeds were queued behind the held-out runs of the Van der Pol and pendulum choices and ran at the end of
# the session that registered it (2026-12-21 eighth). Screen result (episode 1000, the deployed copy): seed 0
# -0.251 (TV 31.6), seed 1 -1.024 (TV 15.2), mean -0.637 against the preset's -1.501: it passes; seeds 2-4 next
# (tma_ma1_seed<N>.csv), run in the ninth session (2026-12-21).
# The choice (seeds 0-4, episode 1000, the deployed copy): -0.251, -1.024, -2.669 (TV 5.2), -2.035 (TV 8.8), -0.440
# (TV 11.5); IQM -1.166 against the preset's -1.531, median -1.024: model_actions: 1 joins the target problem's
# preset (hyperparams/improved/naf.yml). Seed 4's kept copy was at -0.440 by episode 680 (a kept copy's return
# never falls; the rule passes for any seed 4 above -1.534), which decided the rule; seeds 5-9
# (heldout_target_ma1_seed<N>.csv, heldout.yml's commands) were queued then.
# Report:
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/target_model_actions.yml \
#       --seeds 0,1,2,3,4 --only naf:sb3_bnaf/TargetProblem-v0 --out docs/benchmark/screening/target_model_actions/TARGET_MODEL_ACTIONS.md
select_target:
  csv: select_target.csv
  settings: "the preset: noise_greedy_every: 5, policy_kwargs keep_best_greedy=True"
ma1:
  csv: tma_ma1.csv
  settings: "the preset with model_actions: 1"
