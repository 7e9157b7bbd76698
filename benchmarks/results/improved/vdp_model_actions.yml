# Van der Pol: Bellman targets of unplayed actions under the selection (issue #17, 2026-12-21 eighth session).
# The third preset (BNAF, keep_best_greedy + noise_greedy_every 5 + centre_smoothness 0.01; hyperparams/improved/
# bnaf.yml) misses the target gap 0.05 held out (median -0.163) by under-controlling: its deployed controls cost
# 0.004-0.023 (the optimal control 0.019) and end at terminal rewards of -0.076 to -0.747 (the optimal -0.015)
# (benchmarks/results/improved/return_parts_heldout.md). That is the mechanism model_actions targets (OPTIONS.md:
# late in training the replayed actions at the greedy trajectory's states differ by thousandths, so the targets
# there do not shape Q in u). model_actions alone on the authors' settings had the best best-evaluated returns of
# the screen (median -0.079 on seeds 0-4, gap 0.045) and a pinned seed (-3.334); the selection (keep_best_greedy)
# is what keeps a run's best played policy, and the two were never run together.
# Candidates, on top of the preset file (model-based, as model_actions is):
#   csm_ma1: --conf-file hyperparams/improved/bnaf.yml --hyperparams model_actions:1
#   ma1:     --conf-file hyperparams/improved/bnaf.yml --hyperparams model_actions:1 centre_smoothness:0.0
#            (the second preset with model_actions)
# Screen: seeds 0 and 1, 1000 episodes, one core and one CSV per seed (vma_<name>_seed<N>.csv; vma_<name>.csv is
# their concatenation), --torch-compile:
#   python -m sb3_bnaf.benchmark --workers 1 --algos bnaf --envs sb3_bnaf/VanDerPol-v0 --seeds 0 --torch-compile \
#       --conf-file hyperparams/improved/bnaf.yml --hyperparams model_actions:1 \
#       --csv benchmarks/results/improved/vma_csm_ma1_seed0.csv --runs-dir benchmarks/runs/improved/vma_csm_ma1_seed0
# The rule, written before any of these runs started. The preset on seeds 0-1: -0.0716, -0.1373 (mean -0.104),
# TV 1.063, 1.352; on seeds 0-4 IQM -0.092, median TV 1.35 (3x the optimal control's 0.513 is 1.54).
# * Screen: a candidate goes on to seeds 2-4 if its mean final greedy return (episode 1000, the deployed copy) over
#   seeds 0-1 is above -0.104; of two that pass, the higher mean.
# * Choice (seeds 0-4): it becomes the Van der Pol preset if its IQM over seeds 0-4 is above -0.092 and its median
#   TV is at most 1.54 (the chattering target the preset meets held out is not given up). Then seeds 5-9, once.
# Screen result, csm_ma1 (episode 1000, the deployed copy): -0.0421 (TV 1.307), -0.0473 (TV 1.214), mean -0.045: it
# passes. Its deployed controls cost 0.025 and 0.028 and end at -0.018 and -0.019 (the optimal control: 0.019 and
# -0.015; benchmarks/inspect_run.py). The online networks at episode 1000: -0.094 and -0.184.
# ma1 (without centre_smoothness): -0.1168 (TV 2.43), -0.2937 (TV 1.48), mean -0.205: it fails. So csm_ma1 goes
# on to seeds 2-4 (vma_csm_ma1_seed<N>.csv). Its seeds 5-9 (heldout_vdp_ma1_seed<N>.csv, the commands of
# heldout.yml) are queued behind seed 4 and start when a core frees, to fit the session; they are read only after
# the choice on seeds 0-4 is made.
# The choice (seeds 0-4, episode 1000): csm_ma1 -0.0421, -0.0473, -0.0567, -0.7929 (seed 3: the online network
# stuck on a nearly constant control, TV 0.003, no quiet episode better than -0.793), -0.1625; IQM -0.0888 (the
# preset's -0.092), median -0.0567 (gap 0.023); TV 1.307, 1.214, 1.117, 0.003, 2.354, median 1.21 (at most 1.54).
# Both parts of the rule hold: model_actions: 1 joins the Van der Pol preset (hyperparams/improved/bnaf.yml).
# Report:
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/vdp_model_actions.yml \
#       --seeds 0,1 --only bnaf:sb3_bnaf/VanDerPol-v0 --out docs/benchmark/screening/vdp_model_actions/VDP_MODEL_ACTIONS.md
csmooth:
  csv: seeds0-4_csmooth0.01.csv
  settings: "the preset: hyperparams/improved/bnaf.yml (keep_best_greedy, noise_greedy_every 5, centre_smoothness 0.01)"
csm_ma1:
  csv: vma_csm_ma1.csv
  settings: "the preset with model_actions: 1"
ma1:
  csv: vma_ma1.csv
  settings: "the preset with model_actions: 1 and centre_smoothness: 0.0 (the second preset with model_actions)"
