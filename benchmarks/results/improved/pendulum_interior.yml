# The pendulum's interior controls (issue #17, 2026-12-21 ninth session). The optimal control of the pendulum is
# interior on every step: a pumping swing-up whose largest |u| is 1.35 in U = [-2, 2] (sb3_bnaf.optimal.solve, 50
# steps, TV 11.92). The preset (GB-BNAF, keep_best_greedy + noise_greedy_every 5 + hjb_weight 0.1; hyperparams/
# improved/gb_bnaf.yml) deploys controls at a bound on 82-90 % of the steps, and its control cost alone (0.18-0.19,
# benchmarks/results/improved/return_parts_heldout.md) exceeds the target gap 0.10. Nothing aimed at an accurate
# grad_x V moved that (pendulum_control_cost.yml). On Van der Pol the options that gave interior controls act on
# the centre directly: centre_smoothness (CAPS' temporal term on mu~), with model_actions under the selection
# (the fourth Van der Pol preset, TV 2.00 x the optimal). Candidates:
#   gb_csm:   the preset with centre_smoothness 0.01 (GB-BNAF needs create_graph for it: its centre is
#             1/2 r^-1 g^T grad_x V, so the term reaches V's weights through the gradient)
#             --conf-file hyperparams/improved/gb_bnaf.yml --hyperparams centre_smoothness:0.01
#               policy_kwargs:dict(net_arch=[256,128],keep_best_greedy=True,create_graph=True)
#   rb_all:   RB-BNAF (the authors' pendulum entry, P = r dt, a centre network of its own) with the fourth Van der
#             Pol preset's three options
#             --hyperparams noise_greedy_every:5 centre_smoothness:0.01 model_actions:1
#               policy_kwargs:dict(net_arch=[256,128],keep_best_greedy=True)
#   bnaf_all: BNAF (the authors' pendulum entry) with the same three options and the same command
# Screen: seeds 0 and 1, 1000 episodes, one core and one CSV per seed (pi_<name>_seed<N>.csv; pi_<name>.csv is the
# concatenation), e.g.
#   python -m sb3_bnaf.benchmark --workers 1 --algos rb_bnaf --envs sb3_bnaf/Pendulum-v0 --seeds 0 \
#       --hyperparams noise_greedy_every:5 centre_smoothness:0.01 model_actions:1 \
#       "policy_kwargs:dict(net_arch=[256,128],keep_best_greedy=True)" \
#       --csv benchmarks/results/improved/pi_rb_all_seed0.csv --runs-dir benchmarks/runs/improved/pi_rb_all_seed0
# The rule, written before any of these runs started. The preset on seeds 0-1: -0.192 (TV 75.0), -0.207 (TV 95.4),
# mean -0.1995; on seeds 0-4 IQM -0.207. The chattering target is TV <= 35.8 (3 x 11.92).
# * Screen: a candidate goes on to seeds 2-4 if its mean final greedy return (episode 1000, the deployed copy) over
#   seeds 0-1 is above -0.1995, or if that mean is at least -0.2195 (within 0.02) and both seeds' TV are <= 35.8.
#   Of several that pass, the highest mean.
# * Choice (seeds 0-4): it becomes the pendulum preset (in its algorithm's hyperparams/improved/<algo>.yml, and
#   heldout.yml's pendulum entry) if its IQM over seeds 0-4 is above -0.207, or if that IQM is at least -0.227 and
#   its median TV <= 35.8. Then seeds 5-9, once.
# Added after gb_csm's and rb_all's seed 0 (gb_csm -2.279: its kept copy from episode 100 on, no quiet episode
# swung up after it; rb_all -1.704; both fail the screen whatever seed 1 gives, so their seed 1 was not run), before
# they ran, the same rule: smaller weights for gb_csm. GB-BNAF's centre lies up to tens of half-ranges outside U where
# it chatters (pendulum_control_cost.yml: a median of 5.7), so a step across zero costs lambda * O(100), where a
# step's reward is at most 0.004 in size (0.01 * 2^2 * 0.1) and the squared Bellman error smaller still: at 0.01
# the term outweighs the Bellman loss (an estimate, not measured), and these weights bring the two closer:
#   gb_csm1e-4: as gb_csm with centre_smoothness:0.0001
#   gb_csm1e-5: as gb_csm with centre_smoothness:0.00001
# Screen result (episode 1000, the deployed copy; TV in brackets): gb_csm -2.279 (16.9) on seed 0, fails; rb_all
# -1.704 (8.4) on seed 0, fails; bnaf_all -2.610 (3.8) on seed 0, fails (its seed 1 was not run); gb_csm1e-5
# -0.207 (63.8), -0.198 (61.1), mean -0.2023: fails (within 0.02, but the TV is above 35.8); gb_csm1e-4 -0.173
# (50.6), -0.178 (91.5), mean -0.1757: passes, the only one. Its seeds 2-4 (pi_gb_csm1e-4_seed<N>.csv) were queued
# when its seed 1 ended, before bnaf_all's seed 0 and gb_csm1e-5's seed 1 had. When seeds 2 and 3 stood at -0.185
# (episode 880) and -0.2035 (episode 420), the IQM over seeds 0-4 was at least -0.189 whatever seed 4 gives (a
# kept copy's return never falls), so the choice was decided: centre_smoothness 1e-4 with create_graph joins the
# pendulum preset (hyperparams/improved/gb_bnaf.yml), and seeds 5-9 (heldout_pendulum_csm_seed<N>.csv) were queued.
# The choice (seeds 0-4, episode 1000): gb_csm1e-4 -0.173, -0.178, -0.185, -0.186, -0.258 (seed 4 at -1.836 until
# episode 800), IQM -0.183 against -0.207, median -0.185, TV median 64.2 (the TV branch does not hold: above 35.8).
# Report:
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/pendulum_interior.yml \
#       --seeds 0,1,2,3,4 --out docs/benchmark/screening/pendulum_interior/PENDULUM_INTERIOR.md
hjb0.1:
  csv: pc_hjb0.1.csv
  settings: "the preset (GB-BNAF): noise_greedy_every: 5, keep_best_greedy=True, hjb_weight: 0.1"
gb_csm:
  csv: pi_gb_csm.csv
  settings: "the preset with centre_smoothness: 0.01, create_graph=True"
rb_all:
  csv: pi_rb_all.csv
  settings: "RB-BNAF (authors') with noise_greedy_every: 5, keep_best_greedy=True, centre_smoothness: 0.01, model_actions: 1"
bnaf_all:
  csv: pi_bnaf_all.csv
  settings: "BNAF (authors') with noise_greedy_every: 5, keep_best_greedy=True, centre_smoothness: 0.01, model_actions: 1"
gb_csm1e-4:
  csv: pi_gb_csm1e-4.csv
  settings: "the preset with centre_smoothness: 0.0001, create_graph=True"
gb_csm1e-5:
  csv: pi_gb_csm1e-5.csv
  settings: "the preset with centre_smoothness: 0.00001, create_graph=True"
