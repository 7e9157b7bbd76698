# GB-BNAF settings found by Optuna through the Zoo integration (not the authors' settings: those are
# in hyperparams/gb_bnaf.yml and are what the paper benchmark uses). Each entry names its study, a
# journal file in hyperparams/tuned/studies/ (open it with sb3_bnaf.zoo.load_study), and was written by
#   python benchmarks/tuned_file.py --storage hyperparams/tuned/studies/<study>.log --study-name <study> \
#       --algo gb_bnaf --env <env> --episodes 1000
# The study that found it (20 trials of 300 episodes, TPE sampler, median pruner, one evaluation episode):
#   python -m sb3_bnaf.train --algo gb_bnaf --env sb3_bnaf/Pendulum-v0 -optimize --n-trials 20 -n 15000 \
#       --n-evaluations 5 --eval-episodes 1 --num-threads 1 --sampler tpe --pruner median --no-optim-plots \
#       --storage hyperparams/tuned/studies/gb_bnaf_pendulum.log --study-name gb_bnaf_pendulum --seed 0 -f logs/optuna
# Validated at 1000 episodes on seeds 0-2: docs/benchmark/TUNING.md (benchmarks/results/tuning/gb_bnaf_tuned.csv).
# sb3_bnaf/Pendulum-v0: trial 8 of the Optuna study 'gb_bnaf_pendulum', value -0.43034 (the
# greedy return at the trial's end; 16 of 20 trials completed).
sb3_bnaf/Pendulum-v0:
  n_timesteps: 50000
  policy: MlpPolicy
  learning_rate: 0.0015518376225801072
  batch_size: 512
  tau: 0.001794354246470487
  gamma: 1.0
  learning_starts: 512
  train_freq: 1
  gradient_steps: 1
  noise_type: decaying-ornstein-uhlenbeck
  noise_std: 0.4940254272987558
  policy_kwargs: dict(net_arch=[64, 32, 16], squash='tanh', create_graph=False)
  noise_decay_fraction: 0.612190664753134
