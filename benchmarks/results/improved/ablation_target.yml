# The ablation of issue #17 on NAF / the target problem (the family's best there), seeds 0 and 1: the authors'
# settings (hyperparams/naf.yml), each option of the second preset (hyperparams/improved/naf.yml then) alone, and both; the third preset's below.
# keep_best_greedy needs the quiet episodes of noise_greedy_every: 5, so the two are one option here. The run not
# made before (2026-12-22 fourteenth session, the 2-core AMD EPYC VM, family 23 model 1, Zen 1, AVX2; one core per
# run), with --seeds 0 and --seeds 1:
#   python -m sb3_bnaf.benchmark --workers 1 --algos naf --envs sb3_bnaf/TargetProblem-v0 --seeds N --torch-compile \
#       --hyperparams model_actions:1 \
#       --csv benchmarks/results/improved/tabl_ma1_seedN.csv --runs-dir benchmarks/runs/improved/tabl_ma1_seedN
# (tabl_ma1.csv: seeds 0-1 concatenated). Report:
#   python -m sb3_bnaf.improved_report --experiments benchmarks/results/improved/ablation_target.yml --seeds 0,1 \
#       --only naf:sb3_bnaf/TargetProblem-v0 --out docs/benchmark/improved/ablation_target/ABLATION_TARGET.md
# The third preset (2026-12-23 sixteenth session) added n_steps: 3; alone on the authors' settings it ran on the
# 2-core AMD EPYC VM (family 25 model 1, Zen 3, AVX2), one core per run, with --seeds 0 and --seeds 1:
#   python -m sb3_bnaf.benchmark --workers 1 --algos naf --envs sb3_bnaf/TargetProblem-v0 --seeds N --torch-compile \
#       --hyperparams n_steps:3 \
#       --csv benchmarks/results/improved/tabl_n3_seedN.csv --runs-dir benchmarks/runs/improved/tabl_n3_seedN
# (tabl_n3.csv: seeds 0-1 concatenated). All three together is the third preset's seeds 0-1 (tns_n3.csv).
# The fourth preset (2026-12-24 seventeenth session) has n_steps: 5 instead; alone on the authors' settings it ran on
# the 2-core AMD EPYC VM (family 26 model 2, Zen 5), the same command with --hyperparams n_steps:5 (tabl_n5_seedN.csv,
# tabl_n5.csv). All three with it is the fourth preset's seeds 0-1 (t17_n5.csv).
paper:
  csv: ../paper.csv
  settings: "the authors' (hyperparams/naf.yml)"
select:
  csv: select_target.csv
  settings: "keep_best_greedy (with noise_greedy_every: 5) alone (the first preset)"
ma1_alone:
  csv: tabl_ma1.csv
  settings: "model_actions: 1 alone"
both:
  csv: tma_ma1.csv
  settings: "keep_best_greedy and model_actions: 1 (the second preset)"
n3_alone:
  csv: tabl_n3.csv
  settings: "n_steps: 3 alone"
all_three:
  csv: tns_n3.csv
  settings: "keep_best_greedy, model_actions: 1 and n_steps: 3 (the third preset)"
n5_alone:
  csv: tabl_n5.csv
  settings: "n_steps: 5 alone"
all_three_n5:
  csv: t17_n5.csv
  settings: "keep_best_greedy, model_actions: 1 and n_steps: 5 (the fourth preset)"
