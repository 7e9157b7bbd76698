# The pendulum preset's control cost (issue #17, 2026-12-21 eighth session). The held-out runs of the pendulum
# preset (GB-BNAF, keep_best_greedy + noise_greedy_every 5; hyperparams/improved/gb_bnaf.yml) deploy controls at a
# bound of U on 82-90 % of the steps (82-94 % first written here was the online networks'). benchmarks/inspect_run.py splits their returns
# (benchmarks/results/improved/return_parts_heldout.md): a control cost of 0.179-0.193 and a terminal reward of
# -0.009 to -0.071, where the optimal control costs 0.032 and ends at -0.0000. The swing-up is reached; the gap is
# paid in the running cost, and the cost alone exceeds the target gap 0.10. GB-BNAF's greedy action is
# clip(1/2 r^-1 g^T grad_x V) = clip(150 dV/dx2) on this problem (r = 0.01, g = (0, 3)), so an interior control
# needs |dV/dx2| < 0.013 along the trajectory, i.e. a value gradient accurate to a few thousandths.
# Candidates, each on top of the preset, each aimed at an accurate grad_x V (OPTIONS.md):
#   hjb0.1:  --hyperparams hjb_weight:0.1   (the HJB residual; at weight 1.0 on the authors' settings it failed:
#            -2.17 on seed 0)
#   ma1:     --hyperparams model_actions:1  (Bellman targets of unplayed actions: next states spread along g)
#   ma1_ms128: --hyperparams model_actions:1 model_states:128 (and V fitted on drawn states of the batch's box)
#   hjb0.01: --hyperparams hjb_weight:0.01  (only if the cores are free)
# Added after hjb0.1's screen (-0.192, -0.207: it passes; the kept copy of seed 0 has its centre at a median 2.3
# half-ranges from U's centre where the preset's is at 5.7, and a control cost of 0.167 against 0.195), before they
# ran, the same rule: the larger weights
#   hjb0.3:  --hyperparams hjb_weight:0.3
#   hjb1.0:  --hyperparams hjb_weight:1.0
# Screen: seeds 0 and 1, 1000 episodes, one core and one CSV per seed (pc_<name>_seed<N>.csv; pc_<name>.csv is the
# concatenation):
#   python -m sb3_bnaf.benchmark --workers 1 --algos gb_bnaf --envs sb3_bnaf/Pendulum-v0 --seeds 0 \
#       --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams hjb_weight:0.1 \
#       --csv benchmarks/results/improved/pc_hjb0.1_seed0.csv --runs-dir benchmarks/runs/improved/pc_hjb0.1_seed0
# The rule, written before any of these runs started. The preset on seeds 0-1: -0.228, -0.220 (mean -0.224); on
# seeds 0-4 IQM -0.223.
# * Screen: a candidate goes on to seeds 2-4 if its mean final greedy return (episode 1000, the deployed copy) over
#   seeds 0-1 is above -0.224; of several that pass, the highest mean.
# * Choice (seeds 0-4): it becomes the pendulum preset if its IQM over seeds 0-4 is above -0.223. Then seeds 5-9,
#   once.
# Screen result (episode 1000, the deployed copy; TV in brackets): hjb0.1 -0.192 (75.0), -0.207 (95.4), mean -0.200:
# passes; ma1 -0.202 (92.1), -0.210 (56.2), mean -0.206: passes; ma1_ms128 -0.202 (80.4), -0.246 (74.9), mean -0.224:
# fails (-0.22405); hjb0.3 -1.428 (36.5) on seed 0 fails the rule whatever seed 1 gives (the mean is at most -0.714),
# so seed 1 was stopped at episode 20 and hjb1.0 was not run (the larger weight; at 1.0 on the authors' settings
# it failed too). hjb0.1 has the higher mean of the two that pass: seeds 2-4 next (pc_hjb0.1_seed<N>.csv).
# The choice (seeds 0-4, episode 1000): hjb0.1 -0.192, -0.207, -0.208, -0.254, -0.207, IQM -0.207 (the preset's
# -0.223): hjb_weight: 0.1 joins the pendulum preset (hyperparams/improved/gb_bnaf.yml). Seed 4's kept copy was
# already at -0.207 by episode 700 (a kept copy's return never falls), which decided the rule; seeds 5-9
# (heldout_pendulum_hjb_seed<N>.csv, heldout.yml's commands) were queued then.
# Report:
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/pendulum_control_cost.yml \
#       --seeds 0,1 --only gb_bnaf:sb3_bnaf/Pendulum-v0 --out docs/benchmark/screening/control_cost/CONTROL_COST.md
select_pendulum:
  csv: select_pendulum.csv
  settings: "the preset: noise_greedy_every: 5, policy_kwargs keep_best_greedy=True"
hjb0.1:
  csv: pc_hjb0.1.csv
  settings: "the preset with hjb_weight: 0.1"
ma1:
  csv: pc_ma1.csv
  settings: "the preset with model_actions: 1"
ma1_ms128:
  csv: pc_ma1_ms128.csv
  settings: "the preset with model_actions: 1, model_states: 128"
hjb0.3:
  csv: pc_hjb0.3.csv
  settings: "the preset with hjb_weight: 0.3 (seed 0 only)"
