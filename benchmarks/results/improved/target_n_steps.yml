# The target problem: n-step Bellman targets on its preset (issue #17, 2026-12-23 sixteenth session). The target
# problem's only state reward is terminal, -x1^2 - x2^2 - (x3 - 2)^2 - (x4 - 2)^2 at T = 10, 100 steps away from the
# start, and its control cost 0.001 |u|^2 dt is small: with one-step targets and gamma = 1 the terminal reward has to
# travel back 100 steps, one Polyak-averaged target network at a time. The kept copies of the preset (tma_ma1.csv,
# seeds 0-4) were still improving at episodes 880-920 on two seeds, and the first preset's (select_target.csv) at
# 840-1000: the value is still being propagated at the end of the budget. n-step targets (SB3's own n-step replay,
# OPTIONS.md) carry it n steps per update; they were screened on the authors' settings on Van der Pol and the
# pendulum (OPTIONS.md's first table), never on this problem. The dynamics are deterministic, so the only bias of an
# n-step target is that it follows the played (noisy) actions for n - 1 steps; n = 3 keeps that short. Candidate, on
# top of the target problem's preset (NAF, keep_best_greedy + noise_greedy_every 5 + model_actions 1;
# hyperparams/improved/naf.yml):
#   n3: --torch-compile --conf-file hyperparams/improved/naf.yml --hyperparams n_steps:3
# Screen: seeds 0 and 1, 1000 episodes, one core and one CSV per seed (tns_n3_seed<N>.csv; tns_n3.csv is their
# concatenation), e.g.
#   python -m sb3_bnaf.benchmark --workers 1 --algos naf --envs sb3_bnaf/TargetProblem-v0 --seeds 0 --torch-compile \
#       --conf-file hyperparams/improved/naf.yml --hyperparams n_steps:3 \
#       --csv benchmarks/results/improved/tns_n3_seed0.csv --runs-dir benchmarks/runs/improved/tns_n3_seed0
# The rule, written and committed before either run started (target_model_actions4.yml's). The preset (tma_ma1.csv)
# on seeds 0-1: -0.251, -1.024 (mean -0.637); on seeds 0-4 IQM -1.166.
# * Screen: it goes on to seeds 2-4 if its mean final greedy return (episode 1000, the deployed copy) over seeds 0-1
#   is above -0.637.
# * Choice (seeds 0-4): it becomes the target problem's preset if its IQM over seeds 0-4 is above -1.166; then
#   seeds 5-9, once.
# Screen result (2026-12-23, the 2-core AMD EPYC VM (family 25 model 1, Zen 3, AVX2), one core per run, about 9-10
# minutes a run; episode 1000, the deployed copy): seed 0 -0.1120 (TV 16.9; the preset's -0.251), seed 1 -0.2676 (TV
# 12.4; the preset's -1.024), mean -0.1898 against -0.637: it passes, and seeds 2-4 run next. Both kept copies still
# improved late (seed 0 at episode 880, seed 1 at 780 and 960). inspect_run.py: the deployed copies at a bound on
# 13 % and 14 % of the steps, control cost 0.0046 and 0.0079 (the optimal 0.0015), terminal reward -0.1075 and
# -0.2597 (the miss of the target is the gap); the online networks at episode 1000 are worse (-0.249, -3.254).
# Seeds 2-4 (the same machine and form): seed 2 -1.9094 (TV 14.1; the preset's -2.669), seed 3 -0.9024 (TV 9.5; the
# preset's -2.035), seed 4 -0.4715 (TV 10.8; the preset's -0.440). The kept copies improve to the end of the budget
# (seed 2 at episode 1000, seed 3 at 980). inspect_run.py (return_parts_target_n_steps.md): terminal rewards -1.905,
# -0.892, -0.465, control cost 0.005-0.011. Over seeds 0-4: median -0.4715 (the preset's -1.024), IQM -0.5472
# (scipy's trim_mean(0.25): the mean of -0.2676, -0.4715, -0.9024) against the preset's -1.166: **it is chosen** and
# becomes the target problem's third preset in hyperparams/improved/naf.yml. Seeds 5-9 run once
# (heldout_target_n3_seed<N>.csv), queued when seed 4 had ended.
# Report over seeds 0-4:
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/target_n_steps.yml \
#       --seeds 0,1,2,3,4 --only naf:sb3_bnaf/TargetProblem-v0 --out docs/benchmark/screening/target_n_steps/TARGET_N_STEPS.md
preset:
  csv: tma_ma1.csv
  settings: "the target problem's preset: hyperparams/improved/naf.yml (keep_best_greedy, noise_greedy_every 5, model_actions 1)"
n3:
  csv: tns_n3.csv
  settings: "the preset with n_steps: 3"
