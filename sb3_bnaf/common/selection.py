"""Keeping the best policy of the noise-free training episodes (``keep_best_greedy``; not in the paper), and of
greedy episodes of the problem's model played beside training (``model_selection_every``; not in the paper)."""

from __future__ import annotations

import dataclasses
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.noise import ActionNoise
from stable_baselines3.common.vec_env import VecEnv

from sb3_bnaf.common.evaluation import greedy_return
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
            keep_if_best(self.policy, self.policy.q_net_candidate, self.episode_return)
            self.playing = self.policy.playing_candidate = False


def keep_if_best(policy: Any, network: Any, episode_return: float) -> None:
    """Make ``network`` the kept copy if ``episode_return`` beats the kept copy's (``keep_best_greedy``)."""
    if episode_return > policy.best_greedy_return.item():
        policy.q_net_best.load_state_dict(network.state_dict())
        policy.best_greedy_return.fill_(episode_return)


class _OnlinePolicy:
    """``predict()`` of the acting network by the policy's own path (numpy or torch), so that a scored network's
    return is the one its kept copy deploys (the caller sets a quiet episode's candidate aside)."""

    def __init__(self, policy: Any) -> None:
        self.policy = policy

    def predict(self, observation: np.ndarray, deterministic: bool = True) -> tuple[np.ndarray, None]:
        # deterministic=False selects the acting network (playing_net); the policy adds no noise itself.
        return self.policy.predict(observation, deterministic=False)[0], None


class ModelEpisodeSelection:
    """Scores the acting network by a greedy episode of the problem's model every k steps; keeps the best copy.

    ``model_selection_every = k`` (with ``keep_best_greedy=True``): after the updates of every k-th
    environment step the acting network plays one noise-free episode of a private copy of the
    training environment, the problem's own simulator. On this package's deterministic problems
    that return is the network's exact greedy return, and the network becomes the kept copy
    (``q_net_best``) if it beats every copy scored so far, by quiet training episodes or by this.
    The kept copy is only ever deployed: the rollouts, the updates and the random generators are
    those of the same run without the option, and the model's steps are no training data (nothing
    of them enters the replay buffer). It is model-based, as ``model_actions``: a selection among
    the policies training passes through, at the price of one simulated episode per k steps, to be
    compared with model-free peers as such.

    Parameters
    ----------
    policy:
        A :class:`~sb3_bnaf.common.policies.QuadraticPolicy` built with ``keep_best_greedy=True``.
    every:
        k: an episode is scored at the first update at or after each multiple of k environment steps
        (with ``train_freq`` 1, every k-th step).
    """

    def __init__(self, policy: Any, every: int) -> None:
        if not policy.keep_best_greedy:
            raise ValueError(
                f"model_selection_every={every!r} scores networks for the kept copy: it needs "
                "policy_kwargs=dict(keep_best_greedy=True) (with noise_greedy_every: k)"
            )
        self.policy = policy
        self.every = every
        self.env: gym.Env | None = None
        self._last_call: int | None = None  # the step count of the previous update (None: none in this learn())

    def bind(self, env: VecEnv, vec_normalize_env: Any) -> None:
        """Make the private copy of the training environment (from its registered spec).

        Raises
        ------
        ValueError
            If the environment is normalised, not one of this package's problems (a deterministic one,
            whose single episode is the exact return), unregistered, or wrapped by anything but SB3's
            Monitor (the copy would play another problem).
        """
        if vec_normalize_env is not None:
            raise ValueError("model_selection_every > 0 plays the registered environment, without VecNormalize's statistics")
        if not env.has_attr("problem"):
            raise ValueError(
                "model_selection_every > 0 scores a network by one episode, exact only on a deterministic problem of "
                "this package: the environment has no problem"
            )
        spec = env.get_attr("spec", [0])[0]
        if spec is None:
            raise ValueError("model_selection_every > 0 copies the training environment from its registered spec: it has none")
        wrappers = [wrapper.name for wrapper in spec.additional_wrappers if wrapper.name != "Monitor"]
        if wrappers:
            raise ValueError(f"model_selection_every > 0 plays the registered environment, without the wrappers {wrappers}")
        if self.env is not None:
            self.env.close()
        self._last_call = None
        copy = gym.make(dataclasses.replace(spec, additional_wrappers=()))  # SB3's Monitor only counts
        if copy.observation_space != env.observation_space or copy.action_space != env.action_space:
            raise ValueError(
                f"model_selection_every > 0: a copy of {spec.id} has the spaces {copy.observation_space}, {copy.action_space} "
                f"where the training environment has {env.observation_space}, {env.action_space} (a wrapper outside its spec)"
            )
        self.env = copy

    def after_updates(self, num_timesteps: int) -> None:
        """At the first update at or after a multiple of k steps, score the acting network; keep it if the best."""
        previous = num_timesteps - 1 if self._last_call is None else self._last_call
        self._last_call = num_timesteps
        if num_timesteps // self.every == previous // self.every or self.env is None:
            return
        playing = self.policy.playing_candidate
        self.policy.playing_candidate = False  # a quiet episode under way goes on with its candidate afterwards
        try:
            keep_if_best(self.policy, self.policy.acting_net, greedy_return(_OnlinePolicy(self.policy), self.env))
        finally:
            self.policy.playing_candidate = playing
