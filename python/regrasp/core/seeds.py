"""How a trial's randomness is derived from its seed.

All randomness inside a trial comes from :func:`trial_rngs`, so that the same seed gives
bit-identical results whatever process or worker runs it; a campaign derives each trial's
seed from its own with :func:`trial_seed`.
"""

from __future__ import annotations

import numpy as np

__all__ = ["trial_rngs", "trial_seed"]


def trial_rngs(seed: int, n: int) -> list[np.random.Generator]:
    """`n` independent generators for the random sources of one trial (initial pose,
    friction, sensor noise, ...), always spawned in the same order."""
    return [np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(n)]


def trial_seed(campaign_seed: int, index: int) -> int:
    """The seed of trial `index` of a campaign: independent of worker count and order."""
    return int(np.random.SeedSequence([campaign_seed, index]).generate_state(1, np.uint64)[0])
