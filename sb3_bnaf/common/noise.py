"""The authors' exploration noise: Ornstein-Uhlenbeck with a linearly decaying factor."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

import numpy as np
from stable_baselines3.common.noise import ActionNoise, VectorizedActionNoise


class DecaySchedule:
    """The count of finished episodes that sets the factor; one object shared by the copies that use it."""

    def __init__(self) -> None:
        self.episodes = 0


_DecaySchedule = DecaySchedule  # its former name, which models saved before carry in their pickles


class DecayingOrnsteinUhlenbeckNoise(ActionNoise):
    r"""Ornstein-Uhlenbeck noise times a factor that falls linearly per finished episode.

    The noise (in SB3's scaled action units, [-1, 1]) is
    :math:`\text{factor} \cdot \xi_t` with
    :math:`\xi_{t+1} = \xi_t + \theta(\text{mean} - \xi_t)\,\Delta + \sigma\sqrt{\Delta}\,\mathcal{N}(0, 1)`.
    The factor starts at ``initial_factor``, falls by ``(initial_factor - final_factor) /
    decay_episodes`` after every finished episode and stays at ``final_factor`` after that; the
    process restarts from ``initial_noise`` (zero) at every episode start. With the defaults this
    is the authors' noise: θ = 0.15, σ = 0.3, Δ = 1, factor 1 → 0.01 over the training episodes.

    Only finished episodes are counted. SB3 also calls :meth:`reset` when ``learn()`` starts; the
    NAF family's ``learn()`` marks that call (:func:`learn_start`), so that chunked training
    (``learn(..., reset_num_timesteps=False)`` in parts) and a resumed run decay exactly as one
    ``learn()`` call. Under another algorithm (SB3's DDPG, TD3, SAC), a ``learn()`` that starts in
    the middle of an episode counts that episode once; one that starts at an episode boundary (a
    fresh run, or a resume from an episode-end checkpoint) counts nothing.

    Several environments: :meth:`vectorized` makes the per-environment copies that share one
    episode count, so that the decay follows the total number of finished episodes. The NAF
    family's ``learn()`` does this itself when it is given one noise and ``n_envs > 1``; with
    SB3's own algorithms pass ``noise.vectorized(n_envs)``, or each environment's copy (SB3's
    plain deep copies) counts only its own episodes. A deep copy is independent of the original,
    as for any Python object.

    Parameters
    ----------
    mean:
        Mean of the process (default 0), shape (m,).
    sigma:
        Volatility σ (scalar or shape (m,)).
    decay_episodes:
        Number of finished episodes over which the factor falls to ``final_factor``.
    theta:
        Rate of mean reversion θ.
    dt:
        Time step Δ of the process.
    initial_factor, final_factor:
        The factor's start and floor.
    initial_noise:
        Restart value of the process (default zeros).
    action_dim:
        m, when ``mean`` is not given.
    greedy_every:
        Beyond the paper, off by default (0): every ``greedy_every``-th episode is played without
        noise (the process still runs, so the other episodes draw the same noise). Its transitions
        are the greedy policy's own: the critic sees the trajectory that the policy would deploy,
        which the noisy episodes may never visit on an unstable problem (where its value is
        otherwise an extrapolation). With several environments the copies share the episode
        count, so the quiet episodes are those under way while the count is k·j − 1.
    """

    #: Whether a reset counts an episode (False only inside learn_start); a class attribute, so that a
    #: noise pickled before it existed counts too.
    _counting = True
    #: Class default, so that a noise pickled before the option existed has it off.
    greedy_every = 0

    def __init__(
        self,
        mean: np.ndarray | None = None,
        sigma: float | np.ndarray = 0.3,
        decay_episodes: int = 1000,
        theta: float = 0.15,
        dt: float = 1.0,
        initial_factor: float = 1.0,
        final_factor: float = 0.01,
        initial_noise: np.ndarray | None = None,
        action_dim: int | None = None,
        greedy_every: int = 0,
    ) -> None:
        if mean is None:
            if action_dim is None:
                raise ValueError("give the noise's mean or its action_dim")
            mean = np.zeros(action_dim)
        self._mu = np.asarray(mean, dtype=np.float64)
        self._sigma = np.broadcast_to(np.asarray(sigma, dtype=np.float64), self._mu.shape).copy()
        if np.any(self._sigma < 0):
            raise ValueError(f"sigma must be >= 0, got {sigma}")
        if not (isinstance(decay_episodes, (int, np.integer)) and decay_episodes >= 1):
            raise ValueError(f"decay_episodes must be an integer >= 1, got {decay_episodes!r}")
        if not (theta >= 0 and dt > 0):
            raise ValueError(f"theta must be >= 0 and dt > 0, got theta={theta}, dt={dt}")
        if not (0 <= final_factor <= initial_factor):
            raise ValueError(f"need 0 <= final_factor <= initial_factor, got {final_factor} and {initial_factor}")
        if isinstance(greedy_every, bool) or not (isinstance(greedy_every, (int, np.integer)) and greedy_every >= 0):
            raise ValueError(f"greedy_every must be an integer >= 0 (0: off), got {greedy_every!r}")
        self.greedy_every = int(greedy_every)
        self._theta = theta
        self._dt = dt
        self.decay_episodes = int(decay_episodes)
        self.initial_factor = initial_factor
        self.final_factor = final_factor
        self.initial_noise = initial_noise
        self._schedule = DecaySchedule()
        self.noise_prev = np.zeros_like(self._mu)
        super().__init__()
        self._restart()

    @property
    def factor(self) -> float:
        """The current factor: linear in the number of finished episodes, floored."""
        slope = (self.initial_factor - self.final_factor) / self.decay_episodes
        return max(self.final_factor, self.initial_factor - slope * self._schedule.episodes)

    @property
    def greedy_episode(self) -> bool:
        """Whether the episode under way is played without noise (``greedy_every``)."""
        return bool(self.greedy_every) and (self._schedule.episodes + 1) % self.greedy_every == 0

    @property
    def at_episode_start(self) -> bool:
        """Whether no noise has been drawn since the process restarted (the next draw is an episode's first)."""
        return self._steps_since_restart == 0

    @property
    def episodes(self) -> int:
        """Finished episodes counted so far (by all copies together)."""
        return self._schedule.episodes

    def __call__(self) -> np.ndarray:
        noise = (
            self.noise_prev
            + self._theta * (self._mu - self.noise_prev) * self._dt
            + self._sigma * np.sqrt(self._dt) * np.random.normal(size=self._mu.shape)
        )
        self.noise_prev = noise
        self._steps_since_restart += 1
        if self.greedy_episode:
            return np.zeros_like(noise)
        return self.factor * noise

    def _restart(self) -> None:
        self._steps_since_restart = 0
        self.noise_prev = np.zeros_like(self._mu) if self.initial_noise is None else np.asarray(self.initial_noise, float)

    def reset(self) -> None:
        """Called by SB3 at the end of each episode: count it and restart the process.

        A reset with no noise drawn since the last one is not an episode and is not counted, nor
        is one made while :func:`learn_start` is active (SB3's reset when ``learn()`` starts).
        """
        if self._counting and self._steps_since_restart > 0:
            self._schedule.episodes += 1
        self._restart()

    def vectorized(self, n_envs: int) -> VectorizedActionNoise:
        """SB3's per-environment copies of this noise, all sharing this noise's episode count."""
        vectorized = VectorizedActionNoise(self, n_envs)
        for noise in vectorized.noises:
            noise._schedule = self._schedule  # the copies' own process states stay separate
        return vectorized

    def __repr__(self) -> str:
        return (
            f"DecayingOrnsteinUhlenbeckNoise(mu={self._mu}, sigma={self._sigma}, theta={self._theta}, "
            f"decay_episodes={self.decay_episodes}, factor={self.factor:.3f})"
        )


def _decaying_noises(action_noise: ActionNoise | None) -> list[DecayingOrnsteinUhlenbeckNoise]:
    noises = action_noise.noises if isinstance(action_noise, VectorizedActionNoise) else [action_noise]
    return [noise for noise in noises if isinstance(noise, DecayingOrnsteinUhlenbeckNoise)]


@contextmanager
def learn_start(action_noise: ActionNoise | None, episode_continues: bool) -> Iterator[None]:
    """The reset that SB3 makes when ``learn()`` starts is not an episode's end.

    While active, a :class:`DecayingOrnsteinUhlenbeckNoise` (alone or in a vectorised noise) does
    not count its resets; and where ``episode_continues`` (``learn(..., reset_num_timesteps=False)``
    on an environment in the middle of an episode), it also keeps its process state, so that the
    episode goes on with the noise of one uninterrupted ``learn()``.
    """
    noises = _decaying_noises(action_noise)
    saved = [(noise.noise_prev.copy(), noise._steps_since_restart) for noise in noises]
    for noise in noises:
        noise._counting = False
    try:
        yield
    finally:
        for noise, (noise_prev, steps) in zip(noises, saved):
            noise._counting = True
            if episode_continues:
                noise.noise_prev, noise._steps_since_restart = noise_prev, steps
