# The pendulum: the centre kept near U on top of the fifth preset (issue #17, 2026-12-22 fourteenth session).
# The fifth preset (GB-BNAF: keep_best_greedy, noise_greedy_every 5, hjb_weight 0.1, centre_smoothness 1e-3 with
# create_graph, Tanh layers; hyperparams/improved/gb_bnaf.yml) misses the pendulum's targets held out (gap 0.118
# against 0.10, TV 3.70 x the optimal against 3). Where its return goes (benchmarks/inspect_run.py on held-out seed
# 5, 2026-12-22): the deployed copy's greedy control is at a bound on 60 % of the steps, its control cost is 0.147
# (the optimal control's 0.032, never at a bound), its terminal reward -0.020. So the control cost alone is most of
# the gap. GB-BNAF's centre is 1/2 r^-1 g^T grad_x V = 150 dV/dx2 on the pendulum (r = 0.01, g = (0, 3)): a greedy
# control inside U = [-2, 2] needs |dV/dx2| <= 0.0133, and on the online network's own greedy episode its centre's
# |mu~ - c| / s has a median of 2.4 (U's edge is 1) and reaches 36. centre_penalty (OPTIONS.md) adds
# lambda * mean sum_j max(0, |mu~_j - c_j| / s_j - 1)^2; with GB-BNAF it reaches V's weights through grad_x V
# (create_graph, which the preset has). It was screened once on the pendulum, at 0.01 on the authors' settings with
# ReLU (-2.772; create_graph alone there -2.550). 0.01 is the weight at which centre_smoothness, a term of the same
# units (squared half-ranges of U), failed on this preset's ReLU form (-2.279), where 1e-4 and 1e-3 worked; so the
# weights here are those two. Candidates:
#   cp1e-3: --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams centre_penalty:0.001
#   cp1e-4: the same with centre_penalty:0.0001; it runs only if cp1e-3 fails its screen (one candidate at a time:
#           a pendulum run takes about 21 minutes a core on this 2-core VM)
# A departure from the protocol, said here (written after the screens): the diagnostic above read a held-out seed's
# model (seed 5, run once in the thirteenth session), so a held-out seed informed which candidate was screened; the
# screens and the rule read seeds 0-1 only. The same picture is on seeds 0-1 (the preset's pact_tanh seeds 0 and 1,
# inspect_run.py, read after the screens): the deployed control at a bound on 26 % and 12 % of the steps, control
# cost 0.130 and 0.090 (the optimal 0.032), terminal reward -0.023 and -0.014. Neither weight was chosen, so no
# held-out figure rests on it.
# Screen: seeds 0 and 1, 1000 episodes, one core and one CSV per seed (pcp_<name>_seed<N>.csv; pcp_<name>.csv is their
# concatenation), e.g.
#   python -m sb3_bnaf.benchmark --workers 1 --algos gb_bnaf --envs sb3_bnaf/Pendulum-v0 --seeds 0 \
#       --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams centre_penalty:0.001 \
#       --csv benchmarks/results/improved/pcp_cp1e-3_seed0.csv --runs-dir benchmarks/runs/improved/pcp_cp1e-3_seed0
# The rule, written and committed before any of the runs started. The fifth preset (pact_tanh.csv) on seeds 0-1:
# -0.1528, -0.1043 (mean -0.1286), TV 48.9, 37.2; on seeds 0-4 IQM -0.1553, median TV 37.2. The chattering target is
# TV <= 35.8 (3 x the optimal 11.92).
# * Screen: the candidate goes on to seeds 2-4 if its mean final greedy return (episode 1000, the deployed copy)
#   over seeds 0-1 is above -0.1286, or at least -0.1486 (within 0.02) with both seeds' TV <= 35.8.
# * Choice (seeds 0-4): a candidate that went on becomes the pendulum's preset if its IQM over seeds 0-4 is above
#   -0.1553, or at least -0.1753 with a median TV <= 35.8. Then seeds 5-9, once (heldout_pendulum_cp_seed<N>.csv).
# Screen result (cp1e-3; 2026-12-22, the 2-core AMD EPYC VM (family 23 model 1, Zen 1, AVX2), one core per run,
# about 19 minutes a run; episode 1000, the deployed copy): seed 0 -0.1903 (TV 21.1), seed 1 -1.2473 (TV 9.2), mean
# -0.7188 against -0.1286: it fails. inspect_run.py: the centre does stay nearer U (the online network's greedy
# episode, |mu~ - c| / s at most 3.1 and 2.3, median 0.67 and 0.04; the preset's 5.0 and 2.6, median 0.83 and 0.32), but seed 1's deployed copy never
# brings the pendulum up (terminal reward -1.176, control cost 0.071), and seed 0's pays about as much for control as
# the preset's (0.128 against 0.130) and ends farther from the top (terminal reward -0.062 against -0.023). cp1e-4's
# screen runs next.
# Screen result (cp1e-4; the same machine and form): seed 0 -0.1733 (TV 31.1), seed 1 -0.1286 (TV 13.5, 1.14 x the
# optimal), mean -0.1509 against -0.1286; both TVs are <= 35.8, but the mean is 0.0023 below -0.1486: it fails (by
# the rule as written; its TV median, 22.3, is half the preset's 43.1 on these seeds). inspect_run.py: the deployed
# copies at a bound on 52 % and 30 % of the steps (the preset's 26 % and 12 %), control cost 0.159 and 0.100,
# terminal reward -0.014 and -0.029. Neither weight goes on; the pendulum's preset stays the fifth.
# Every inspect_run.py figure above is in return_parts_centre_penalty.md (its command in its first line).
# Report:
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/pendulum_centre_penalty.yml \
#       --seeds 0,1 --only gb_bnaf:sb3_bnaf/Pendulum-v0 --out docs/benchmark/screening/pendulum_centre_penalty/PENDULUM_CENTRE_PENALTY.md
preset:
  csv: pact_tanh.csv
  settings: "the fifth pendulum preset (Tanh; hyperparams/improved/gb_bnaf.yml)"
cp1e-3:
  csv: pcp_cp1e-3.csv
  settings: "the preset with centre_penalty: 0.001"
cp1e-4:
  csv: pcp_cp1e-4.csv
  settings: "the preset with centre_penalty: 0.0001"
