"""A refinement throw's stored vision error, as the campaign rebuilds it on resume."""

from __future__ import annotations

import math

from regrasp.experiments.throwcatch.config import RefinementSection
from regrasp.experiments.throwcatch.vision import ZERO, VisionError, next_residual


def test_a_stored_vision_error_is_read_back_as_written() -> None:
    e = VisionError.from_metrics({"vision_ex": 0.002, "vision_ez": "-0.001", "vision_epitch": 0.01})
    assert (e.x, e.z, e.pitch) == (0.002, -0.001, 0.01)
    assert e.seen
    assert next_residual(ZERO, e, RefinementSection()) != ZERO


def test_a_throw_that_raised_leaves_the_residual_as_it_was() -> None:
    # A trial that raised is stored with empty metric fields (the run store's CSV).
    e = VisionError.from_metrics({"vision_ex": "", "vision_ez": "", "vision_epitch": ""})
    assert math.isnan(e.x) and not e.seen
    r = (0.001, -0.002, 0.003)
    assert next_residual(r, e, RefinementSection()) == r
    assert not VisionError.from_metrics({}).seen
