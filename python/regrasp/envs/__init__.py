"""The plants as Gymnasium environments, one per strategy, with the papers' controllers
as experts (:func:`expert`). Importing this package registers them::

    import gymnasium
    import regrasp.envs

    env = gymnasium.make("regrasp/InHand-v0", quick=True)
    policy = regrasp.envs.expert(env)
    obs, info = env.reset(options={"trial": 0})
    done = False
    while not done:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        done = terminated or truncated
    print(info["success"])

``regrasp/InHand-v0``, ``regrasp/ThrowCatch-v0``, ``regrasp/Scoop-v0``,
``regrasp/FourFinger-v0``, ``regrasp/Spin-v0``: each is its experiment's trial, run by the
experiment's own trial function (plant, sensor models, control timing, recorder and
judge on the lockstep driver, :mod:`regrasp.experiments.lockstep`), with the env in the
controller's place: the trial's control hook (:mod:`regrasp.experiments.control_hook`)
hands every control tick to :meth:`~gymnasium.Env.step`, in a worker thread with a strict
hand-off (:mod:`regrasp.envs.episode`), so there is one trial loop, the experiment's.

Spaces: the observation is a ``Dict`` of what the controller is given at the tick (its
sensor readings at their rates, latencies and noise, and the loop time ``time_ns`` in
integer ns; never the simulator's state); the action is a ``Box`` of its command with
the actuator limits as bounds (actions are clipped to them). Each strategy's module
lists its keys and units (:mod:`regrasp.envs.inhand`, ...).

Timing: one ``step`` is one control tick. The observation returned at tick ``k`` holds
the readings the controller would read at ``t_k``; the action given to the next
``step`` is the command of tick ``k`` and acts as the trial's commands act (through the
loop's compute budget and the command delay line, held over ``[t_k, t_k + period)``
and on). The episode ends when the trial does: after its last tick, the judge gives its
verdict from ground truth. ``terminated`` is True when the trial ended by its own rule
(the throw's hold after the apex its controller planned, the scoop's ``done`` or
``missed``, the spin's hold, a safe stop) or, for the fixed-length trials (in-hand,
four-finger), at their end, where the judge reads them whole; ``truncated`` is True when
an open-ended trial reached its time limit (throw 4 s, scoop 1 s, spin
``max_duration``). The last step's observation repeats the last tick's. The experiment's
controller keeps running beside the policy on the same readings, as the trial's
bookkeeper: its phase is recorded and where a trial ends by its controller's phase or
plan (throw, scoop, spin) the episode ends by the same rule; its command is replaced.

Reward: ``shaping * (phi(s') - phi(s))`` every step, plus 1.0 at the last step when the
judge's verdict is a success. ``phi`` is the strategy's potential in [-1, 0] from ground
truth (0 at the goal; each strategy's module states it), so the shaping is potential
based: it sums to ``shaping * (phi(end) - phi(start))`` and leaves the best policy
unchanged. ``shaping`` defaults to 0.1; 0 gives the verdict alone. The last step's
``info`` has ``success``, ``failure`` (the judge's class, "" on success) and ``metrics``
(the trial's row of ``trials.csv``).

Episodes: made with ``config`` (the experiment's config fields, as a TOML file sets
them; ``quick=True`` starts from its quick campaign), an env draws its episodes from the
campaign's trials (``env.unwrapped.trials``; or the ``trials`` given). ``reset(seed=s,
options=...)``: ``options={"trial": i}`` picks trial ``i``, ``options={"key": {...}}``
the first whose key matches, neither draws one from the env's generator; the trial runs
with seed ``s`` when given, else with the campaign's seed of the trial picked by option
(so ``reset(options={"trial": i})`` is the campaign's trial ``i``), else with a seed from
the env's generator. The same seed and options give the same episode, bit for bit.
``render_mode="rgb_array"`` renders the plant at the last observation's instant.
"""

from __future__ import annotations

import gymnasium

from regrasp.envs.base import RegraspEnv
from regrasp.envs.expert import Expert, VectorExpert, expert
from regrasp.envs.fourfinger import FourFingerEnv
from regrasp.envs.inhand import InHandEnv
from regrasp.envs.scoop import ScoopEnv
from regrasp.envs.spin import SpinEnv
from regrasp.envs.throwcatch import ThrowCatchEnv

__all__ = [
    "ENVIRONMENTS",
    "Expert",
    "FourFingerEnv",
    "InHandEnv",
    "RegraspEnv",
    "ScoopEnv",
    "SpinEnv",
    "ThrowCatchEnv",
    "VectorExpert",
    "expert",
]

#: The environments by Gymnasium id.
ENVIRONMENTS: dict[str, type[RegraspEnv]] = {
    cls.strategy.env_id: cls for cls in (InHandEnv, ThrowCatchEnv, ScoopEnv, FourFingerEnv, SpinEnv)
}


def _register() -> None:
    for env_id, cls in ENVIRONMENTS.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(id=env_id, entry_point=f"{cls.__module__}:{cls.__name__}")


_register()
