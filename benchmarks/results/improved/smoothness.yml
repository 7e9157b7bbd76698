# action_smoothness (issue #17, 2026-12-21): CAPS' temporal term, the weight times the mean squared step of the
# greedy action between a replayed transition's two states, in half-ranges of U. It targets the chattering that
# the held-out runs measured: Van der Pol's deployed control (the keep_best_greedy preset) has a median total
# variation of 2.50, 4.9x the optimal 0.513; the issue's target is 3x (1.54).
# Screen (seeds 0-1, 1000 episodes, one core each), on the Van der Pol preset (hyperparams/improved/bnaf.yml):
#   python -m sb3_bnaf.benchmark --workers 1 --algos bnaf --envs sb3_bnaf/VanDerPol-v0 --seeds 0,1 --torch-compile \
#       --conf-file hyperparams/improved/bnaf.yml --hyperparams action_smoothness:0.01 \
#       --csv benchmarks/results/improved/screen_smooth0.01.csv --runs-dir benchmarks/runs/improved/screen_smooth0.01
#   the same with action_smoothness:0.1                                                    (screen_smooth0.1)
# The rule, written before any of these runs started. The preset on seeds 0-1: returns -0.140, -0.083, TV 1.61,
# 2.15; on seeds 0-4 IQM -0.100, median TV 2.15.
# * Screen: a weight goes on to seeds 2-4 if its mean TV over seeds 0-1 is below the preset's (1.88) by 30 % or
#   more and its mean return is within 0.02 of the preset's (-0.112); of two that pass, the lower mean TV.
# * Choice (seeds 0-4): it becomes the Van der Pol preset if its IQM return is >= -0.100 and its median TV < 2.15,
#   or its median TV <= 1.54 (the 3x target) and its IQM return >= -0.110. Then seeds 5-9, once.
# Report:
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/smoothness.yml --seeds 0,1 \
#       --only bnaf:sb3_bnaf/VanDerPol-v0 --out docs/benchmark/screening/smoothness/SMOOTHNESS.md
select_vdp:
  csv: select_vdp.csv
  settings: "the Van der Pol preset (hyperparams/improved/bnaf.yml: noise_greedy_every: 5, keep_best_greedy=True)"
smooth0.01:
  csv: screen_smooth0.01.csv
  settings: "the preset and action_smoothness: 0.01"
smooth0.1:
  csv: screen_smooth0.1.csv
  settings: "the preset and action_smoothness: 0.1"
