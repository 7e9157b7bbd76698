# The ablation of issue #17 on GB-BNAF / pendulum (the family's best there), seeds 0 and 1: each option of the fifth
# preset (hyperparams/improved/gb_bnaf.yml then; the sixth preset's two changes below) alone on the authors' settings (hyperparams/gb_bnaf.yml), the presets that
# added them one at a time, and all four together (the fifth preset). keep_best_greedy needs the quiet episodes of
# noise_greedy_every: 5, so the two are one option here; centre_smoothness reaches GB-BNAF's V only with
# create_graph=True, so the two are one option too. The three runs not made before (2026-12-22 fourteenth session,
# the 2-core AMD EPYC VM, family 23 model 1, Zen 1, AVX2; one core per run), each with --seeds 0 and --seeds 1:
#   python -m sb3_bnaf.benchmark --workers 1 --algos gb_bnaf --envs sb3_bnaf/Pendulum-v0 --seeds N \
#       --hyperparams hjb_weight:0.1 \
#       --csv benchmarks/results/improved/pabl_hjb0.1_seedN.csv --runs-dir benchmarks/runs/improved/pabl_hjb0.1_seedN
#   the same with --hyperparams centre_smoothness:0.001 "policy_kwargs:dict(net_arch=[256,128],create_graph=True)"
#       (pabl_csm1e-3_seedN.csv)
#   the same with --hyperparams "policy_kwargs:dict(net_arch=[256,128],activation_fn=nn.Tanh)" (pabl_tanh_seedN.csv)
# (pabl_<name>.csv: seeds 0-1 concatenated). Report:
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/ablation_pendulum.yml --seeds 0,1 \
#       --only gb_bnaf:sb3_bnaf/Pendulum-v0 --out docs/benchmark/improved/ablation_pendulum/ABLATION_PENDULUM.md
# The sixth preset (2026-12-23 sixteenth session) changed hjb_weight to 0.3 and added the centre penalty 1e-4 from the
# run's middle; its two new options alone on the authors' settings ran on the 2-core AMD EPYC VM (family 25 model 1,
# Zen 3, AVX2), one core per run, with --seeds 0 and --seeds 1:
#   python -m sb3_bnaf.benchmark --workers 1 --algos gb_bnaf --envs sb3_bnaf/Pendulum-v0 --seeds N \
#       --hyperparams hjb_weight:0.3 \
#       --csv benchmarks/results/improved/pabl_hjb0.3_seedN.csv --runs-dir benchmarks/runs/improved/pabl_hjb0.3_seedN
#   the same with --hyperparams centre_penalty:0.0001 centre_penalty_start:0.5 \
#       "policy_kwargs:dict(net_arch=[256,128],create_graph=True)"   (pabl_cp1e-4s0.5_seedN.csv; the penalty reaches
#       GB-BNAF's centre only with create_graph=True, so the two are one option here)
# All of them together is the sixth preset's seeds 0-1 (p16_hjb0.3_cp1e-4_start0.5.csv).
# The seventh and eighth presets (2026-12-25) added two updates per step (gradient_steps 2) and the model's selection
# (model_selection_every 10, which needs keep_best_greedy's kept copy, so it is measured on top of the first preset's
# keep_best_greedy: the row `select` is its comparison). Run in the twentieth session (the 2-core AMD EPYC VM, family
# 26 model 2, Zen 5, AVX-512; one core per run), with --seeds 0 and --seeds 1:
#   python -m sb3_bnaf.benchmark --workers 1 --algos gb_bnaf --envs sb3_bnaf/Pendulum-v0 --seeds N \
#       --hyperparams gradient_steps:2 \
#       --csv benchmarks/results/improved/pabl_gs2_seedN.csv --runs-dir benchmarks/runs/improved/pabl_gs2_seedN
#   the same with --hyperparams noise_greedy_every:5 "policy_kwargs:dict(net_arch=[256,128],keep_best_greedy=True)" \
#       model_selection_every:10                                              (pabl_select_ms10_seedN.csv)
# All of them together is the eighth preset's seeds 0-1 (p21_ms10.csv).
# Result (224 s, 302 s, 246 s, 313 s a run): gradient_steps 2 alone -1.4888 (TV 60.3), -0.4697 (TV 73.6), mean -0.979
# (the authors' -0.672); keep_best_greedy with model_selection_every 10 -0.1920 (TV 74.9), -0.1910 (TV 91.3), mean
# -0.1915 (keep_best_greedy alone, select_pendulum.csv: -0.2276, -0.2202, mean -0.224); all of them (the eighth
# preset) -0.1038, -0.0944, mean -0.0991 (pabl_<name>.csv: seeds 0-1 concatenated).
paper:
  csv: ../paper.csv
  settings: "the authors' (hyperparams/gb_bnaf.yml)"
select:
  csv: select_pendulum.csv
  settings: "keep_best_greedy (with noise_greedy_every: 5) alone (the first preset)"
hjb_alone:
  csv: pabl_hjb0.1.csv
  settings: "hjb_weight: 0.1 alone"
csm_alone:
  csv: pabl_csm1e-3.csv
  settings: "centre_smoothness: 0.001 (with create_graph=True) alone"
tanh_alone:
  csv: pabl_tanh.csv
  settings: "activation_fn=nn.Tanh alone"
select_hjb:
  csv: pc_hjb0.1.csv
  settings: "keep_best_greedy and hjb_weight: 0.1 (the second preset)"
select_hjb_csm:
  csv: pcs_csm1e-3.csv
  settings: "keep_best_greedy, hjb_weight: 0.1 and centre_smoothness: 0.001 (the fourth preset)"
all_four:
  csv: pact_tanh.csv
  settings: "keep_best_greedy, hjb_weight: 0.1, centre_smoothness: 0.001 and Tanh (the fifth preset)"
hjb0.3_alone:
  csv: pabl_hjb0.3.csv
  settings: "hjb_weight: 0.3 alone"
cp_middle_alone:
  csv: pabl_cp1e-4s0.5.csv
  settings: "centre_penalty: 1e-4 from the run's middle (centre_penalty_start: 0.5, with create_graph=True) alone"
all_of_them:
  csv: p16_hjb0.3_cp1e-4_start0.5.csv
  settings: "keep_best_greedy, hjb_weight: 0.3, centre_smoothness: 0.001, Tanh and centre_penalty: 1e-4 from the run's middle (the sixth preset)"
gs2_alone:
  csv: pabl_gs2.csv
  settings: "gradient_steps: 2 alone (the seventh preset's)"
select_ms10:
  csv: pabl_select_ms10.csv
  settings: "keep_best_greedy (with noise_greedy_every: 5) and model_selection_every: 10 (the eighth preset's, on the first's selection)"
all_eight:
  csv: p21_ms10.csv
  settings: "all of them together (the eighth preset)"
