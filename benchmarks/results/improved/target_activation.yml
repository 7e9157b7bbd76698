# The target problem: a smooth activation in the networks instead of the paper's ReLU (issue #17, 2026-12-22
# thirteenth session). The target problem's optimal control is smooth and its action gap the smallest of the four
# (at most 3.5e-4 per step, TUNING.md section 2); its preset's deployed control has a TV of 4.17 x the optimal held
# out. NAF's V, centre and P are ReLU networks, so the greedy action mu(x) is a piecewise linear function squashed
# by tanh, and V piecewise linear. A smooth activation is the same model class with continuous derivatives (the
# pendulum's screen of it, pendulum_activation.yml, gives the mechanism for GB-BNAF). The activation is the policy's
# activation_fn, SB3's own keyword; nothing else changes. Candidates, on top of the target problem's preset (NAF,
# keep_best_greedy + noise_greedy_every 5 + model_actions 1; hyperparams/improved/naf.yml):
#   tanh: --torch-compile --conf-file hyperparams/improved/naf.yml \
#       --hyperparams "policy_kwargs:dict(net_arch=[256,128],keep_best_greedy=True,activation_fn=nn.Tanh)"
#   silu: the same with activation_fn=nn.SiLU
# Screen: seeds 0 and 1, 1000 episodes, one core and one CSV per seed (tact_<name>_seed<N>.csv; tact_<name>.csv is
# their concatenation).
# The rule, written and committed before any of the runs started. The preset (tma_ma1.csv) on seeds 0-1: -0.251,
# -1.024 (mean -0.637); on seeds 0-4 IQM -1.166.
# * Screen (each candidate): it goes on to seeds 2-4 if its mean final greedy return (episode 1000, the deployed
#   copy) over seeds 0-1 is above -0.637.
# * Choice (seeds 0-4): a candidate that went on becomes the target problem's preset if its IQM over seeds 0-4 is
#   above -1.166; where both pass, the one with the higher IQM. Then seeds 5-9, once.
# Not run yet (2026-12-22 thirteenth session): both Tanh runs started after the pendulum's held-out seeds and were
# stopped at episodes 257 and 233 of 1000 for the session's closing work. Their partial rows (seed 0 -10.79 at episode
# 240, seed 1 -2.77 at 220; early, and far from a final return) were read when they were stopped and not kept; the
# screen, as written above, is still to run from the start.
# Screen result (tanh; run 2026-12-22 fourteenth session from the start, the stopped runs' directories deleted first;
# the 2-core AMD EPYC VM, family 23 model 1, Zen 1, AVX2, one core per run, --torch-compile, about 26 minutes a run;
# episode 1000, the deployed copy): seed 0 -2.698 (TV 5.9), seed 1 -2.459 (TV 11.1), mean -2.578 against the
# preset's -0.637: it fails. SiLU's screen has not run; its entry is left out below until it runs. The screen's report
# is the command below with --seeds 0,1.
# Report:
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/target_activation.yml \
#       --seeds 0,1,2,3,4 --only naf:sb3_bnaf/TargetProblem-v0 --out docs/benchmark/screening/target_activation/TARGET_ACTIVATION.md
preset:
  csv: tma_ma1.csv
  settings: "the target problem's preset: hyperparams/improved/naf.yml (ReLU)"
tanh:
  csv: tact_tanh.csv
  settings: "the preset with activation_fn=nn.Tanh"
