# The target problem, seventeenth session (issue #17, 2026-12-24): longer n-step targets on top of the third preset
# (NAF: keep_best_greedy, noise_greedy_every 5, model_actions 1, n_steps 3; hyperparams/improved/naf.yml), whose
# held-out gap is 1.100 (target 0.50; the first preset's 0.786).
# What motivates them (seeds 0-4 only, target_n_steps.yml): the only state reward is terminal, 100 steps from the
# start, and n_steps 3 on the second preset raised the IQM over seeds 0-4 from -1.166 to -0.547, four seeds of five
# better; its kept copies still improve at the end of the budget (seed 2 at episode 1000, seed 3 at 980), so the
# terminal reward reaches the early steps too slowly. Longer targets carry it back further per update:
#   n5:  --torch-compile --conf-file hyperparams/improved/naf.yml --hyperparams n_steps:5
#   n10: --torch-compile --conf-file hyperparams/improved/naf.yml --hyperparams n_steps:10
# Screen: seeds 0 and 1, 1000 episodes, one core and one CSV per seed (t17_<name>_seed<N>.csv; t17_<name>.csv is
# their concatenation), e.g.
#   python -m sb3_bnaf.benchmark --workers 1 --algos naf --envs sb3_bnaf/TargetProblem-v0 --seeds 0 --torch-compile \
#       --conf-file hyperparams/improved/naf.yml --hyperparams n_steps:5 \
#       --csv benchmarks/results/improved/t17_n5_seed0.csv --runs-dir benchmarks/runs/improved/t17_n5_seed0
# Machine: the 2-core AMD EPYC VM of family 26 model 2 (Zen 5, AVX-512); the presets' numbers are from Zen 3 (see
# pendulum_round17.yml for the check that this machine gives Zen 3's runs).
# The rule, written and committed before any of the runs started. The third preset (tns_n3.csv) on seeds 0-1:
# -0.1120, -0.2676 (mean -0.1898); on seeds 0-4 IQM -0.547.
# * Screen: a candidate passes if its mean final greedy return (episode 1000, the deployed copy) over seeds 0-1 is
#   above -0.1898. If both pass, only the one with the higher mean goes on to seeds 2-4.
# * Choice (seeds 0-4): it becomes the target problem's preset if its IQM over seeds 0-4 is above -0.547. Then
#   seeds 5-9, once (heldout_target_t17_seed<N>.csv).
# Screen, seed 0 (2026-12-24, the Zen 5 VM, one core per run, about 10-15 minutes a run; episode 1000, the deployed
# copy): n5 -0.0411 (TV 12.9; the preset's -0.1120), n10 -0.3864 (TV 14.1).
# CORRECTION. The first version of this paragraph (commit b28372d, "Target round 17: n_steps 5 fails the screen on
# seed 0 alone"; commit c17c3c6's message "n_steps 10 (-0.7216) fail" carries the same misreading, a mean of n10's
# seed 1 and n5's seed 0) swapped the two seed-0 results: the two CSVs' last rows were printed in the shell's glob order
# (t17_n10_... before t17_n5_...) and read in the opposite one. On that misreading n5 was declared failed, its seed-1
# run stopped at its start, and n10's seed 1 was run as the live candidate. The rows above are the runs' own (each
# log prints its n_steps). What the rule says on the correct reading:
# * n10: seed 1 -1.4020 (TV 9.0; the preset's -0.2676), mean -0.8942 against -0.1898: it fails. Its kept copy on
#   seed 1 is at a bound on all 100 steps (inspect_run.py: control cost 0.0191, terminal reward -1.3829; the online
#   network's V(z) -3.01 where its return is -5.12).
# * n5: passes if its seed 1 gives more than -0.3386. Its seed 1 was started when the error was found (2026-12-24
#   01:21), and its seed 2 once a core was free, before the screen's result (to save time; used only if it passes).
#   The clipped double V candidate registered in the misread version (twin, below) had run 120 episodes; it was
#   stopped for n5's seed 1 and its rows deleted.
# Amended before n5's seed-1 result (for the session's compute, as pendulum_round17.yml): if seeds 0-3 already decide
# the choice whatever seed 4 gives, seeds 5-9 may be queued while seed 4 runs.
# Registered for a later session's screen (the same rule), not run here:
#   twin: --torch-compile --conf-file hyperparams/improved/naf.yml \
#       --hyperparams policy_kwargs:"'dict(net_arch=[256, 128], keep_best_greedy=True, n_value_networks=2)'"
#     clipped double V (OPTIONS.md), never screened on the target problem: n10 seed 1's online critic rates the
#     initial state 2.1 above the return its policy gets.
# n5 seed 1 (the same machine and form): -0.0417 (TV 12.4; the preset's -0.2676), mean -0.0414 against -0.1898: **it
# passes**, and seeds 2-4 run (seed 2 already running, seeds 3-4 queued at once). inspect_run.py: the deployed copies
# of seeds 0 and 1 at a bound on 3 % and 0 % of the steps, control cost 0.0029 and 0.0040 (the optimal 0.0015),
# terminal reward -0.0383 and -0.0377 (the preset's -0.1075 and -0.2597: return_parts_target_n_steps.md); their online
# networks at episode 1000 -0.1544 and -0.3767. Seed 1's kept copy passed -0.05 at episode 560.
# n5 seed 2 (the same machine and form): -0.2455 (TV 15.0; the preset's -1.9094). Seed 3 at episode 500: -0.9414.
# The choice is decided here, whatever seeds 3 and 4 give: a keep_best_greedy run's evaluated return is its best
# quiet episode's so far, so it never falls (checked on the 22 per-seed CSVs of tns_n3, t17, p16 and
# heldout_target_n3: no evaluation after episode 0 below the one before it), seed 3 ends at -0.9414 or above, and
# with seed 4 anywhere the IQM over seeds 0-4 is at least the mean of -0.9414, -0.2455 and -0.0417, -0.4095, above
# The monotonicity check, from the repository root (prints the files whose evaluations ever fall; none):
#   python -c "import csv,glob; fs=[f for p in ('tns_n3','t17_*','p16_*','heldout_target_n3') for f in glob.glob(
#     'benchmarks/results/improved/'+p+'_seed[0-9].csv')]; print(len(fs), [f for f in fs if (lambda r: any(b < a for a, b
#     in zip(r, r[1:])))([float(x['greedy_return']) for x in csv.DictReader(open(f)) if x['episode'] != '0'])])"
# -0.547. **n5 is chosen**: it becomes the target problem's fourth preset in hyperparams/improved/naf.yml (n_steps
# 5). Seeds 5-9 are queued at once, once each (heldout_target_t17_seed<N>.csv), behind seed 4 (seed 3 running):
#   python -m sb3_bnaf.benchmark --workers 1 --algos naf --envs sb3_bnaf/TargetProblem-v0 --seeds N --torch-compile \
#       --conf-file hyperparams/improved/naf.yml --hyperparams n_steps:5 \
#       --csv benchmarks/results/improved/heldout_target_t17_seedN.csv --runs-dir benchmarks/runs/improved/heldout_target_t17_seedN
# Seeds 3-4 (the same machine and form): seed 3 -0.2600 (TV 16.7; the preset's -0.9024), seed 4 -0.0162 (TV 22.5;
# the preset's -0.4715). Over seeds 0-4: -0.0411, -0.0417, -0.2455, -0.2600, -0.0162, median -0.0417 (the preset's
# -0.4715), IQM -0.1094 (the mean of -0.2455, -0.0417, -0.0411) against -0.547; every seed better than the preset's.
# inspect_run.py (return_parts_target_round17.md): the deployed copies' terminal rewards -0.011 to -0.253, control
# cost 0.003-0.007.
# Report over seeds 0-4 (n10's seeds 0-1 only):
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/target_round17.yml \
#       --seeds 0,1,2,3,4 --only naf:sb3_bnaf/TargetProblem-v0 --out docs/benchmark/screening/target_round17/TARGET_ROUND17.md
preset:
  csv: tns_n3.csv
  settings: "the target problem's third preset (hyperparams/improved/naf.yml: n_steps 3)"
n5:
  csv: t17_n5.csv
  settings: "the preset with n_steps: 5"
n10:
  csv: t17_n10.csv
  settings: "the preset with n_steps: 10"
