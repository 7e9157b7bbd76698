"""Keeping the best policy of the noise-free training episodes (``keep_best_greedy``; not in the paper)."""

from __future__ import annotations

from typing import Any

import numpy as np
from stable_baselines3.common.noise import ActionNoise

from sb3_bnaf.common.noise import DecayingOrnsteinUhlenbeckNoise


class GreedyEpisodeSelection:
    """Plays each noise-free training episode with a frozen copy of the acting network; keeps the best copy.

    With ``noise_greedy_every: k`` every k-th training episode is played without exploration noise.
    Here the policy plays such an episode with a copy of its acting network taken at the episode's
    first step (``q_net_candidate``), while the online network trains on as usual. On this package's
    problems the dynamics and the initial state are deterministic, so that episode's return is the
    copy's exact greedy return, the one :func:`~sb3_bnaf.common.evaluation.greedy_episode` measures
    (to the float32 rounding of the vectorised environment's rewards). The best copy so far is kept
    (``q_net_best``, its return ``best_greedy_return``), and ``predict(deterministic=True)`` acts with
    it: the deployed policy is the best one the training episodes have played, chosen without an
    environment step beyond the training budget. The rollouts keep acting with the online network.

    The noise-free episodes are not an evaluation outside training: they are training episodes whose
    transitions go to the replay buffer as any other. On a problem with a random initial state or
    random dynamics one episode would be a noisy estimate, and the best of many noisy estimates is
    biased upwards; the option is meant for deterministic problems. Under ``VecNormalize(norm_obs=True)``
    the kept copy played with the observation statistics of its episode, which move on afterwards.
    A checkpoint taken inside a quiet episode resumes with that episode unscored.

    Parameters
    ----------
    policy:
        A :class:`~sb3_bnaf.common.policies.QuadraticPolicy` built with ``keep_best_greedy=True``.
    """

    def __init__(self, policy: Any) -> None:
        self.policy = policy
        #: Whether the episode under way is a noise-free one played by the candidate copy.
        self.playing = False
        self.episode_return = 0.0

    @staticmethod
    def check(action_noise: ActionNoise | None, n_envs: int) -> None:
        """The option needs one environment and a noise with noise-free episodes.

        Raises
        ------
        ValueError
            If ``n_envs`` is not 1 or the noise has no ``greedy_every``.
        """
        if n_envs != 1:
            raise ValueError(f"keep_best_greedy=True scores one environment's quiet episodes: n_envs must be 1, got {n_envs}")
        if not (isinstance(action_noise, DecayingOrnsteinUhlenbeckNoise) and action_noise.greedy_every >= 1):
            raise ValueError(
                "keep_best_greedy=True keeps the best policy of the noise-free training episodes: it needs "
                "action_noise=DecayingOrnsteinUhlenbeckNoise(..., greedy_every=k) with k >= 1 "
                f"(noise_greedy_every: k in a hyperparameter file), got {action_noise!r}"
            )

    def before_action(self, action_noise: DecayingOrnsteinUhlenbeckNoise, learning_started: bool) -> None:
        """At a noise-free episode's first step, freeze the acting network into the candidate copy.

        Before ``learning_starts`` SB3 plays uniform random actions, so such an episode is not a greedy one.
        An episode already under way when training resumes (a checkpoint in mid-episode) is not scored.
        """
        if action_noise.at_episode_start:
            self.playing = learning_started and action_noise.greedy_episode
            self.episode_return = 0.0
            if self.playing:
                self.policy.q_net_candidate.load_state_dict(self.policy.acting_net.state_dict())
        self.policy.playing_candidate = self.playing

    def after_step(self, rewards: np.ndarray, dones: np.ndarray) -> None:
        """Add the step's reward; at the episode's end keep the candidate if its return is the best so far."""
        if not self.playing:
            return
        self.episode_return += float(rewards[0])
        if dones[0]:
            if self.episode_return > self.policy.best_greedy_return.item():
                self.policy.q_net_best.load_state_dict(self.policy.q_net_candidate.state_dict())
                self.policy.best_greedy_return.fill_(self.episode_return)
            self.playing = self.policy.playing_candidate = False
