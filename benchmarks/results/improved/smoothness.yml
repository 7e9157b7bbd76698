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
# What happened (2026-12-21): the first version, action_smoothness, penalised the step of the greedy action
# mu = tanh(mu~). With 0.01, seed 0's centre went 9-71 half-ranges out of U and its greedy action sat at -1 on every
# step from the first quiet episodes on (kept copy -19.531 from episode 20 to 1000, the online network's final greedy
# return -25.77, TV 0: benchmarks/inspect_run.py on its run); seed 1 was at -2.738 at episode 160. It fails the
# screen's rule on seed 0 alone (a mean over seeds 0-1 of at most -9.8), so both were stopped and 0.1 was not run
# (screen_smooth0.01.csv keeps seed 0 to episode 1000). The step of tanh(mu~) also shrinks as mu~ leaves U, so the
# penalty rewarded saturation. The option now penalises the step of the centre mu~ itself (centre_smoothness; NAF's
# centre is its greedy action). Registered before its runs, the same rule and preset:
#   ... --seeds 0 --hyperparams centre_smoothness:0.01 --csv .../screen_csmooth0.01_seed0.csv   (one core)
#   ... --seeds 1 --hyperparams centre_smoothness:0.01 --csv .../screen_csmooth0.01_seed1.csv   (the other core)
# (two CSVs so that the two seeds run at once; the report reads them as one experiment: screen_csmooth0.01.csv,
# their concatenation).
# Screen result (episode 1000): seed 0 -0.0716 (TV 1.063), seed 1 -0.1373 (TV 1.352): mean return -0.104 (the
# preset's -0.112), mean TV 1.21 (the preset's 1.88, 36 % lower). It passes; seeds 2-4 run next (seeds0-4_csmooth0.01
# _seed<N>.csv, one CSV per seed so that two run at once; their concatenation with seeds 0-1 is seeds0-4_csmooth0.01.csv).
# Seeds 5-9 (heldout_csmooth_seed<N>.csv) are queued behind seed 4 and started when a core frees, to fit the session;
# they are read only after the choice on seeds 0-4 is made.
# The choice (seeds 0-4, episode 1000): -0.0716, -0.1373, -0.0668, -0.0652, -0.1584, IQM -0.092 (the preset's
# -0.100); TV 1.063, 1.352, 2.234, 0.779, 2.527, median 1.35 (the preset's 2.15; 3x the optimal is 1.54). Both
# branches of the rule hold: centre_smoothness: 0.01 joins the Van der Pol preset (hyperparams/improved/bnaf.yml).
# Report:
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/smoothness.yml --seeds 0,1,2,3,4 \
#       --only bnaf:sb3_bnaf/VanDerPol-v0 --out docs/benchmark/screening/smoothness/SMOOTHNESS.md
select_vdp:
  csv: select_vdp.csv
  settings: "the Van der Pol preset (hyperparams/improved/bnaf.yml: noise_greedy_every: 5, keep_best_greedy=True)"
smooth0.01:
  csv: screen_smooth0.01.csv
  settings: "the preset and a penalty 0.01 on the greedy action's step (the first version; seed 0 only)"
csmooth0.01:
  csv: seeds0-4_csmooth0.01.csv
  settings: "the preset and centre_smoothness: 0.01 (seeds 0-1 the screen, 2-4 the choice)"
