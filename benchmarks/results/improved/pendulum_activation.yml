# The pendulum: a smooth activation in the networks instead of the paper's ReLU (issue #17, 2026-12-22 thirteenth
# session). GB-BNAF's centre is 1/2 r^-1 g^T grad_x V. With ReLU layers V is piecewise linear in x, so grad_x V is
# piecewise constant: the centre jumps where the state crosses from one linear region into the next, and within a
# region the HJB residual (hjb_weight, which reads grad_x V) and the centre's smoothness (centre_smoothness) see a
# gradient whose own derivative in x is zero. The pendulum's preset pays 0.14-0.18 for control where the optimal
# control pays 0.032, and its deployed controls' TV is 3.81 x the optimal held out (target 3). A smooth activation
# makes grad_x V continuous (the usual choice for networks trained on an HJB residual). The activation is the
# policy's activation_fn, SB3's own keyword; nothing else changes. Candidates, on top of the pendulum's preset
# (GB-BNAF: keep_best_greedy, noise_greedy_every 5, hjb_weight 0.1, centre_smoothness 1e-3 with create_graph;
# hyperparams/improved/gb_bnaf.yml):
#   tanh: --conf-file hyperparams/improved/gb_bnaf.yml \
#       --hyperparams "policy_kwargs:dict(net_arch=[256,128],keep_best_greedy=True,create_graph=True,activation_fn=nn.Tanh)"
#   silu: the same with activation_fn=nn.SiLU
# Screen: seeds 0 and 1, 1000 episodes, one core and one CSV per seed (pact_<name>_seed<N>.csv; pact_<name>.csv is
# their concatenation), e.g.
#   python -m sb3_bnaf.benchmark --workers 1 --algos gb_bnaf --envs sb3_bnaf/Pendulum-v0 --seeds 0 \
#       --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams "policy_kwargs:dict(...)" \
#       --csv benchmarks/results/improved/pact_tanh_seed0.csv --runs-dir benchmarks/runs/improved/pact_tanh_seed0
# The rule, written and committed before any of the runs started. The preset (pcs_csm1e-3.csv) on seeds 0-1:
# -0.2017, -0.1726 (mean -0.1872), TV 33.8, 30.0 (median 31.9); on seeds 0-4 IQM -0.187, median TV 33.8. The
# chattering target is TV <= 35.8 (3 x the optimal 11.92).
# * Screen (each candidate): it goes on to seeds 2-4 if its mean final greedy return (episode 1000, the deployed
#   copy) over seeds 0-1 is above -0.1872, or at least -0.2072 (within 0.02) with both seeds' TV <= 35.8 and their
#   median TV below 31.9.
# * Choice (seeds 0-4): a candidate that went on becomes the pendulum's preset if its IQM over seeds 0-4 is above
#   -0.187, or at least -0.207 with a median TV below 33.8; where both candidates pass, the one with the higher IQM.
#   Then seeds 5-9, once (heldout_pendulum_act_seed<N>.csv).
# Screen result (tanh; 2026-12-22, the 2-core AMD EPYC VM (family 23 model 1, Zen 1, AVX2), one core per run,
# about 21 minutes a run; episode 1000, the deployed copy): seed 0 -0.1528 (TV 48.9), seed 1 -0.1043 (TV 37.2; gap
# 0.072), mean -0.1286 against the preset's -0.1872: it passes on the return and goes on to seeds 2-4 (TV above the
# preset's 33.8, 30.0 on both seeds).
# Amended after tanh's screen (whose progress was read while it ran) and before SiLU's runs or tanh's seeds 2-4: a
# pendulum run takes about 21 minutes a core on this machine, so SiLU's screen runs after tanh's seeds 2-4 and does
# not enter this choice: the choice on seeds 0-4 is tanh's alone (its rule as above), and SiLU's screen is a
# record.
# The choice (tanh, seeds 0-4, episode 1000, the deployed copy): -0.1528, -0.1043, -0.1597 (TV 33.4), -0.1656 (TV
# 26.9), -0.1535 (TV 43.1); IQM -0.1553 (the preset's -0.187), median -0.1535, median TV 37.2 (the preset's 33.8):
# the return rule passes, and Tanh layers are the pendulum's preset (hyperparams/improved/gb_bnaf.yml). Seeds 0-3
# had decided it (the IQM at -0.159 or above whatever seed 4 gave), so seeds 5-9 were queued after seed 3, with
# seed 4 still running (heldout_pendulum_act_seed<N>.csv; heldout.yml's pendulum_act).
# SiLU's screen did not run in this session: one run started and was stopped after a minute, for the held-out
# seeds; its entry is left out below until it runs.
# Held out (seeds 5-9, run once, heldout.yml's pendulum_act; the same machine and form): -0.1667 (TV 36.3), -0.1303
# (48.0), -0.1504 (66.7), -0.1574 (40.9), -0.1364 (44.0); median -0.1504 (gap 0.118, target 0.10), IQM -0.148, TV
# median 44.0 (3.70 x the optimal). The fourth preset on the same seeds: -0.2045, -0.1834, -0.1847, -0.2912, -0.1960
# (median -0.1960): better on every seed; the chattering target still not met.
# Report:
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/pendulum_activation.yml \
#       --seeds 0,1,2,3,4 --only gb_bnaf:sb3_bnaf/Pendulum-v0 --out docs/benchmark/screening/pendulum_activation/PENDULUM_ACTIVATION.md
preset:
  csv: pcs_csm1e-3.csv
  settings: "the fourth pendulum preset (ReLU; hyperparams/improved/gb_bnaf.yml before this choice)"
tanh:
  csv: pact_tanh.csv
  settings: "the preset with activation_fn=nn.Tanh"
