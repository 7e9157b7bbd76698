# The pendulum, fifteenth session (issue #17, 2026-12-22): two candidates on top of the fifth preset (GB-BNAF:
# keep_best_greedy, noise_greedy_every 5, hjb_weight 0.1, centre_smoothness 1e-3 with create_graph, Tanh layers;
# hyperparams/improved/gb_bnaf.yml), whose held-out gap is 0.118 (target 0.10) and TV 3.70 x the optimal (target 3).
# What motivates them (seeds 0-1 only): the fourteenth session's centre-penalty screen (pendulum_centre_penalty.yml)
# at weight 1e-4 halved the TV on seeds 0-1 (31.1 and 13.5 against the preset's 48.9 and 37.2) and lost 0.022 of the
# mean return (-0.1509 against -0.1286); at 1e-3 seed 1 never swung up. A weight between 0 and 1e-4 may keep most of
# the TV's fall at a smaller cost in return. The second candidate: with Tanh layers V is smooth, so the HJB residual
# (hjb_weight), which reads grad_x V and so the greedy control 150 dV/dx2, now constrains a gradient that varies with
# x; at weight 1 it failed only on the authors' ReLU networks (OPTIONS.md), and the ablation (ablation_pendulum.yml)
# shows it adding to the selection (-0.224 -> -0.200) at 0.1. Candidates, one at a time (a pendulum run takes about
# 19 minutes a core on this 2-core VM):
#   cp3e-5: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams centre_penalty:3e-5
#   hjb0.3: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams hjb_weight:0.3
#           (runs only if cp3e-5 fails its screen)
# Screen: seeds 0 and 1, 1000 episodes, one core and one CSV per seed (p15_<name>_seed<N>.csv; p15_<name>.csv is
# their concatenation), e.g.
#   python -m sb3_bnaf.benchmark --workers 1 --algos gb_bnaf --envs sb3_bnaf/Pendulum-v0 --seeds 0 \
#       --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams centre_penalty:3e-5 \
#       --csv benchmarks/results/improved/p15_cp3e-5_seed0.csv --runs-dir benchmarks/runs/improved/p15_cp3e-5_seed0
# The rule, written and committed before any of the runs started (the same as pendulum_centre_penalty.yml's). The
# fifth preset (pact_tanh.csv) on seeds 0-1: -0.1528, -0.1043 (mean -0.1286), TV 48.9, 37.2; on seeds 0-4 IQM
# -0.1553, median TV 37.2. The chattering target is TV <= 35.8 (3 x the optimal 11.92).
# * Screen: a candidate goes on to seeds 2-4 if its mean final greedy return (episode 1000, the deployed copy) over
#   seeds 0-1 is above -0.1286, or at least -0.1486 (within 0.02) with both seeds' TV <= 35.8.
# * Choice (seeds 0-4): a candidate that went on becomes the pendulum's preset if its IQM over seeds 0-4 is above
#   -0.1553, or at least -0.1753 with a median TV <= 35.8. Then seeds 5-9, once (heldout_pendulum_p15_seed<N>.csv).
#   If seeds 0-3 already decide the choice whatever seed 4 gives, seeds 5-9 may be queued while seed 4 runs.
# Screen result (cp3e-5; 2026-12-22, the 2-core AMD EPYC VM (family 23 model 1, Zen 1, AVX2), one core per run,
# about 19 minutes a run; episode 1000, the deployed copy): seed 0 -0.1305 (TV 25.8; the preset's -0.1528, TV 48.9),
# seed 1 -0.1733 (TV 51.9; the preset's -0.1043, TV 37.2), mean -0.1519 against -0.1286, below -0.1486 and seed 1's
# TV above 35.8: it fails. inspect_run.py (return_parts_round15.md): the deployed copies at a bound on 30 % and 46 %
# of the steps, control cost 0.122 and 0.168 (the preset's 0.130 and 0.090), terminal reward -0.009 and -0.006; seed
# 1's online network at episode 1000 is far off (-3.667, its centre up to 51 half-ranges outside U). hjb0.3's screen
# runs next.
# Amended while hjb0.3's screen ran (its progress read, neither seed finished) and before any run of this third
# candidate: SiLU layers instead of the preset's Tanh, the candidate pendulum_activation.yml left unrun (a smooth
# activation that, unlike Tanh, does not saturate):
#   silu: --conf-file hyperparams/improved/gb_bnaf.yml \
#       --hyperparams "policy_kwargs:dict(net_arch=[256,128],keep_best_greedy=True,create_graph=True,activation_fn=nn.SiLU)"
# It runs only if hjb0.3 fails its screen, under the same screen and choice rules (against the fifth preset).
# Screen result (hjb0.3; the same machine and form): seed 0 -0.1386 (TV 47.6), seed 1 -0.1349 (TV 24.4), mean -0.1367
# against -0.1286: within 0.02 of it, but seed 0's TV is above 35.8: it fails. Both seeds better than cp3e-5's mean;
# against the preset, seed 0 better (-0.1528) and seed 1 worse (-0.1043). inspect_run.py (return_parts_round15.md):
# the deployed copies at a bound on 38 % and 42 % of the steps, control cost 0.114 and 0.127, terminal reward -0.024
# and -0.008. SiLU's screen runs next.
# Screen result (silu; the same machine and form): seed 0 -0.1973 (TV 67.9), seed 1 -0.1862 (TV 45.3), mean -0.1918
# against -0.1286: it fails. Both seeds reached about -0.2 early (seed 0 -0.1973 at episode 160, kept to the end;
# seed 1 -0.2050 at 180, then -0.1862 from 840): worse than Tanh and about where the fourth preset (ReLU) ended on
# these seeds (-0.2017, -0.1726). None of these three goes on.
# Amended after the three screens above and before any run of this fourth candidate (seeds 0-1 only informed it):
# hjb0.3 ended both seeds near -0.137 with seed 0's control cost the lowest of the round (0.114) but its TV 47.6;
# centre_penalty 1e-4 (pendulum_centre_penalty.yml) halved both seeds' TV (31.1, 13.5) at a cost in return. The two
# act on different things (grad_x V's accuracy along the replayed states; the centre's distance from U), so:
#   hjb0.3_cp1e-4: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams hjb_weight:0.3 centre_penalty:0.0001
# Under the same screen and choice rules (against the fifth preset). The session has about 110 minutes left at its
# start, so if it passes its screen, seeds 2-4 run and the choice is made, and seeds 5-9 wait for the next session.
# Screen result (hjb0.3_cp1e-4; the same machine and form): seed 0 -0.1256 (TV 15.3), seed 1 -0.1196 (TV 33.2), mean
# -0.1226 against -0.1286, both TVs <= 35.8: it passes (on the return, and within the TV bound) and goes on to seeds
# 2-4, which started at once. Better than the preset on seed 0 (-0.1528) and worse on seed 1 (-0.1043).
# inspect_run.py (return_parts_round15.md): the deployed copies at a bound on 48 % and 8 % of the steps, control cost
# 0.116 and 0.094, terminal reward -0.009 and -0.025; the online networks at episode 1000 are far worse (-3.354,
# -0.325): the deployed copies are the selection's.
# Seeds 2-3 (hjb0.3_cp1e-4; the same machine and form, with the CI job sharing the cores): seed 2 -1.6464 (TV 5.9),
# seed 3 -1.1698 (TV 10.4): neither swings the pendulum up (the deployed copies' terminal rewards -1.595 and -1.076,
# control cost 0.051 and 0.094; return_parts_round15.md); their kept copies are from episodes 880 and 380, and the
# online networks at episode 1000 are worse (-2.352, -3.316). The preset had -0.1597 and -0.1656 on these seeds. So
# the IQM over seeds 0-4 is at most -0.4717 whatever seed 4 gives (scipy's trim_mean(0.25), as rliable's IQM: it
# drops the lowest and the highest of five, so at best the mean of -1.1698, -0.1256, -0.1196),
# below -0.1753: it is not chosen, seeds 5-9 are not run, and the pendulum's preset stays the fifth. Seed 4 runs as a
# record.
# Seed 4 (the record): -0.1573 (TV 38.0; the preset's -0.1535, TV 43.1). Over seeds 0-4: median -0.1573 (the
# preset's -0.1535), IQM -0.4842 (the preset's -0.1553), median TV 15.3 (1.29 x the optimal; the preset's 37.2):
# where it swings up it plays the preset's return with a fraction of its chattering, but two seeds of five never
# swing up. The report over seeds 0-4:
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/pendulum_round15.yml \
#       --seeds 0,1,2,3,4 --only gb_bnaf:sb3_bnaf/Pendulum-v0 \
#       --out docs/benchmark/screening/pendulum_round15/seeds0-4/PENDULUM_ROUND15_SEEDS0-4.md
# Report:
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/pendulum_round15.yml \
#       --seeds 0,1 --only gb_bnaf:sb3_bnaf/Pendulum-v0 --out docs/benchmark/screening/pendulum_round15/PENDULUM_ROUND15.md
preset:
  csv: pact_tanh.csv
  settings: "the fifth pendulum preset (Tanh; hyperparams/improved/gb_bnaf.yml)"
cp3e-5:
  csv: p15_cp3e-5.csv
  settings: "the preset with centre_penalty: 3e-5"
hjb0.3:
  csv: p15_hjb0.3.csv
  settings: "the preset with hjb_weight: 0.3"
silu:
  csv: p15_silu.csv
  settings: "the preset with SiLU layers instead of Tanh"
hjb0.3_cp1e-4:
  csv: p15_hjb0.3_cp1e-4.csv
  settings: "the preset with hjb_weight: 0.3 and centre_penalty: 1e-4"
