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
# Screen, seed 0 (2026-12-24, the Zen 5 VM, one core per run, about 14 minutes a run; episode 1000, the deployed
# copy): n5 -0.3864 (TV 14.1), n10 -0.0411 (TV 12.9; the preset's -0.1120). With seed 0 at -0.3864, n5's mean over
# seeds 0-1 cannot be above -0.1898 (a return is never positive here), so it fails the screen whatever seed 1 gives:
# its seed-1 run was stopped at the start (no row kept) and the core given to the next run. n10 passes if its seed 1
# gives more than -0.3385.
# n10 seed 1 (the same machine and form): -1.4020 (TV 9.0; the preset's -0.2676), mean -0.7216 against -0.1898: it
# fails. The kept copy is at a bound on all 100 steps (inspect_run.py: control cost 0.0191, terminal reward
# -1.3829; the online network's V(z) -3.01 where its return is -5.12). **No candidate of round 17 passes; the third
# preset stays.**
# Registered after these runs (seeds 0-1 informed it), before its run, for a later session's screen (this session
# has compute for seed 0 only, recorded as t17_twin_seed0.csv; the screen needs seed 1 too, same rule):
#   twin: --torch-compile --conf-file hyperparams/improved/naf.yml \
#       --hyperparams policy_kwargs:"'dict(net_arch=[256, 128], keep_best_greedy=True, n_value_networks=2)'"
#     clipped double V (OPTIONS.md), never screened on the target problem: n10 seed 1's online critic and the
#     preset's kept copies that end on a bound (100 % of the steps) are policies whose critic rates them above
#     their return.
preset:
  csv: tns_n3.csv
  settings: "the target problem's third preset (hyperparams/improved/naf.yml: n_steps 3)"
n5:
  csv: t17_n5.csv
  settings: "the preset with n_steps: 5"
n10:
  csv: t17_n10.csv
  settings: "the preset with n_steps: 10"
