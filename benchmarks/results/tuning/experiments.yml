# The 1000-episode tuning experiments, each a `python -m sb3_bnaf.benchmark` CSV beside this file,
# with the settings that differ from the authors' (hyperparams/<algo>.yml) and where the command
# is written down. benchmarks/best_settings.py reads this list; an experiment counts for an
# (algorithm, problem) only where it finished all of seeds 0-4 there.
paper.csv:
  path: ../paper.csv
  settings: "the authors' (hyperparams/)"
  doc: docs/benchmark/RESULTS.md
lr_linear.csv:
  settings: "learning_rate: lin_1e-3"
  doc: docs/benchmark/TUNING.md §3A
gb_create_graph.csv:
  settings: "create_graph=True"
  doc: docs/benchmark/TUNING.md §3B
noise_0.6.csv:
  settings: "noise_std: 0.6"
  doc: docs/benchmark/TUNING.md §3C
gb_bnaf_tuned.csv:
  settings: "study gb_bnaf_pendulum, trial 8"
  doc: docs/benchmark/TUNING.md §4C
rb_bnaf_tuned.csv:
  settings: "hyperparams/tuned/rb_bnaf.yml (study rb_bnaf_vanderpol, trial 8)"
  doc: docs/benchmark/TUNING.md §4D
bnaf_trial68.csv:
  settings: "hyperparams/tuned/bnaf.yml (study bnaf_pendulum, trial 68)"
  doc: docs/benchmark/TUNING.md §4E
bnaf_trial21.csv:
  settings: "study bnaf_pendulum, trial 21"
  doc: docs/benchmark/TUNING.md §4E
gb_bnaf_dubins_trial22.csv:
  settings: "study gb_bnaf_dubins, trial 22"
  doc: docs/benchmark/TUNING.md §4F
gb_create_graph_lr_linear.csv:
  settings: "create_graph=True and learning_rate: lin_1e-3 (seeds 0-1 only)"
  doc: docs/benchmark/TUNING.md §3D
batch_512.csv:
  settings: "batch_size: 512 (seeds 0-1 only)"
  doc: docs/benchmark/TUNING.md §3D
