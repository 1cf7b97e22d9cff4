"""The four-finger campaign's regrasps: which three-finger grasp hands over to which
(section 5.2), and the grasps they use.

"There are four pairs of combination in order to transit from the stable three-fingered
grasping state to the stable three-fingered grasping state via four-fingered grasping
state" (section 5.2). Every grasp holds the thumb (the only finger that opposes the
others), so the three-finger grasps are {1,2,3}, {1,2,4} and {1,3,4}; the four run here
are the paper's pair (A) {1,2,4} -> (B) {1,2,3} of sections 5.2-5.3, its reverse
{1,2,3} -> {1,2,4}, and the two that hand over to {1,3,4}: {1,2,4} -> {1,3,4} (the index
hands to the middle finger) and {1,2,3} -> {1,3,4} (the index hands to the ring finger).
Together they hand the grasp to and from every finger.
"""

from __future__ import annotations

from collections.abc import Sequence

__all__ = ["GRASPS", "TRANSITIONS", "Fingers", "name"]

Fingers = tuple[int, int, int]
TRANSITIONS: tuple[tuple[Fingers, Fingers], ...] = (
    ((0, 1, 3), (0, 1, 2)),
    ((0, 1, 2), (0, 1, 3)),
    ((0, 1, 3), (0, 2, 3)),
    ((0, 1, 2), (0, 2, 3)),
)
#: Every grasp a campaign uses (the lift holds the first): each must hold the pipe.
GRASPS: tuple[Fingers, ...] = tuple(sorted({g for pair in TRANSITIONS for g in pair}))


def name(fingers: Sequence[int], sep: str = "") -> str:
    """The fingers in the paper's numbering (1-4), e.g. ``"124"``."""
    return sep.join(str(f + 1) for f in fingers)
