"""``python -m sb3_bnaf.enjoy``: the RL Zoo's ``enjoy`` script, with the optimality gap.

Every flag of ``rl_zoo3 enjoy`` works unchanged (``--algo``, ``--env``, ``-f``, ``--exp-id``,
``-n``, ``--no-render``, ``--load-best``, ...). On a problem with a stored optimal value J*
(:func:`sb3_bnaf.optimal.reference_value`) it finally prints the mean episode return beside J*
and the gap J* - return. On an environment without on-screen ("human") rendering, such as the
paper's problems, rendering is switched off, as with ``--no-render``. Example::

    python -m sb3_bnaf.enjoy --algo gb_bnaf --env sb3_bnaf/VanDerPol-v0 -f logs --no-render -n 110
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper
from stable_baselines3.common.vec_env.base_vec_env import VecEnvStepReturn

from sb3_bnaf.train import patched_argv
from sb3_bnaf.zoo import optimal_value, register
from sb3_bnaf.zoo.hooks import ZooHook

__all__ = ["EpisodeReturnRecorder", "format_gap", "main"]


class EpisodeReturnRecorder(VecEnvWrapper):
    """Records every finished episode's return in float64 (the Zoo prints them rounded to 2 decimals).

    :param venv: The environment built by the Zoo.
    :param env_id: Its id (for the J* look-up).
    :param render: False to make ``render()`` a no-op (an env without "human" rendering).
    """

    def __init__(self, venv: VecEnv, env_id: str, render: bool = True) -> None:
        super().__init__(venv)
        self.env_id = env_id
        self.episode_returns: list[float] = []
        self.env_kwargs: dict[str, Any] = {}
        self._render = render
        self._running = np.zeros(self.num_envs, dtype=np.float64)

    def reset(self) -> Any:
        self._running[:] = 0.0
        return self.venv.reset()

    def step_wait(self) -> VecEnvStepReturn:
        obs, rewards, dones, infos = self.venv.step_wait()
        self._running += np.asarray(rewards, dtype=np.float64)
        for i in np.flatnonzero(dones):
            self.episode_returns.append(float(self._running[i]))
            self._running[i] = 0.0
        return obs, rewards, dones, infos

    def render(self, mode: str | None = None) -> np.ndarray | None:
        return self.venv.render(mode) if self._render else None


def format_gap(env_id: str, returns: Sequence[float], optimum: float) -> str:
    """One line: mean return (± std over episodes), J* and the optimality gap J* - return."""
    mean = float(np.mean(returns))
    return (
        f"Optimality gap on {env_id} over {len(returns)} episode(s): return {mean:.6g} +/- {float(np.std(returns)):.2g}, "
        f"J* = {optimum:.6g}, gap = {optimum - mean:.6g}"
    )


def _has_human_render(env_id: str, env_kwargs: dict[str, Any] | None) -> bool:
    """Whether the environment offers on-screen rendering (``render_mode="human"``)."""
    kwargs = {key: value for key, value in (env_kwargs or {}).items() if key != "render_mode"}
    env = gym.make(env_id, **kwargs)
    try:
        return "human" in env.metadata.get("render_modes", [])
    finally:
        env.close()


def recording_hook(recorders: list[EpisodeReturnRecorder]) -> ZooHook:
    """A hook: within its block, the Zoo's ``enjoy`` builds its env through :class:`EpisodeReturnRecorder`."""
    import rl_zoo3.enjoy
    import rl_zoo3.utils

    original: Callable[..., VecEnv] = rl_zoo3.enjoy.create_test_env

    def create_test_env(env_id: str, *args: Any, **kwargs: Any) -> VecEnv:
        render = kwargs.get("should_render", True)
        if render and not _has_human_render(env_id, kwargs.get("env_kwargs")):
            print(f"{env_id} has no on-screen rendering: running without it (as with --no-render)")
            kwargs["should_render"] = render = False
        recorder = EpisodeReturnRecorder(original(env_id, *args, **kwargs), env_id, render=render)
        recorder.env_kwargs = dict(kwargs.get("env_kwargs") or {})
        recorders.append(recorder)
        return recorder

    return ZooHook(rl_zoo3.enjoy, "create_test_env", create_test_env, expected=rl_zoo3.utils.create_test_env)


def main(argv: Sequence[str] | None = None, prog: str = "python -m sb3_bnaf.enjoy") -> int:
    """Run the Zoo's ``enjoy`` with this package's algorithms, then print the optimality gap.

    Parameters
    ----------
    argv:
        The command-line arguments (default: ``sys.argv[1:]``).
    prog:
        The program name shown in usage and error messages.

    Returns
    -------
    int
        0 (errors raise, as in the Zoo).
    """
    import rl_zoo3.enjoy

    register()
    recorders: list[EpisodeReturnRecorder] = []
    hook = recording_hook(recorders)
    with hook.installed(), patched_argv(prog, argv):
        rl_zoo3.enjoy.enjoy()
    hook.check_used("rl_zoo3.enjoy.enjoy()")  # else no gap would be printed, without a word
    for recorder in recorders:
        optimum = optimal_value(recorder.env_id, recorder.env_kwargs)
        if optimum is None:
            if optimal_value(recorder.env_id) is not None:
                print(
                    f"No optimality gap: the stored J* of {recorder.env_id} is for its default settings (and other "
                    f"steps dt), not {recorder.env_kwargs}; compute J* with: sb3-bnaf optimal --env {recorder.env_id} ..."
                )
            continue
        if recorder.episode_returns:
            print(format_gap(recorder.env_id, recorder.episode_returns, optimum))
        else:
            print(f"No episode of {recorder.env_id} finished within -n steps: no gap to report (J* = {optimum:.6g})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
