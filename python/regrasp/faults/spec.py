"""The ``[faults]`` table of an experiment's config: what goes wrong, and when.

Times are loop time in seconds (the trial's instant 0, as its lockstep loop counts it).
A camera fault acts on the frames *exposed* in its span; an encoder fault on the
readings taken in its span; a timing fault on the control ticks released in its span::

    [[faults.camera]]
    kind = "drop"          # or "freeze" (the last good frame's content, fresh timestamps), "nan"
    start = 0.05
    duration = 0.03

    [[faults.encoders]]
    kind = "spike"         # or "stuck" (the channel keeps the reading it had at the start)
    channel = 0
    offset = 0.2           # added to the reading (rad, the reading's unit)
    start = 0.06
    duration = 0.001

    [faults.timing]
    compute = 0.0015       # virtual compute of each tick in the span (s)
    budget = 0.001         # the control task's budget (s); default: its period
    policy = "fault"       # rtloop's overrun policy: record, hold, skip, fault
    start = 0.05
    duration = 0.05
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field

from regrasp.core.config_errors import StrictModel

__all__ = ["CameraFault", "EncoderFault", "Faults", "Span", "TimingFault", "faults_field", "without_default_faults"]


class Span(StrictModel):
    """``[start, start + duration)`` of loop time (s)."""

    start: float = Field(ge=0.0, le=100.0, description="loop time the fault starts (s)")
    duration: float = Field(gt=0.0, le=100.0, description="how long it lasts (s)")

    def contains(self, t_ns: int) -> bool:
        """Whether loop instant ``t_ns`` lies in the span."""
        start_ns = round(self.start * 1e9)
        return start_ns <= t_ns < start_ns + round(self.duration * 1e9)


class CameraFault(Span):
    """Frames exposed in the span are ``drop``-ped (the controller keeps seeing the last
    good one, with its old exposure time), ``freeze``-d (the last good frame's content
    with each new frame's exposure time: stale data that looks fresh) or ``nan``."""

    kind: Literal["drop", "freeze", "nan"]


class EncoderFault(Span):
    """Channel ``channel`` of the encoder bank: a ``spike`` adds ``offset`` to its
    readings in the span; ``stuck`` keeps the reading it had when the span began."""

    kind: Literal["spike", "stuck"]
    channel: int = Field(default=0, ge=0, le=63)
    offset: float = Field(default=0.1, ge=-1e3, le=1e3, description="added by a spike (the reading's unit)")


class TimingFault(Span):
    """Control ticks released in the span compute for ``compute`` s (rtloop's virtual
    compute time) against a budget of ``budget`` s (default: the control period);
    an overrun follows ``policy`` (rtloop's: ``record`` counts it, ``hold`` keeps the
    previous command, ``skip`` skips the next release, ``fault`` holds and makes a safe
    stop after ``max_consecutive_overruns`` in a row: libfranka's rule of 20)."""

    compute: float = Field(gt=0.0, le=1.0, description="virtual compute time of each tick in the span (s)")
    budget: float | None = Field(default=None, gt=0.0, le=1.0, description="the control task's budget (s)")
    policy: Literal["record", "hold", "skip", "fault"] = "fault"
    max_consecutive_overruns: int = Field(default=20, ge=1, le=1_000_000)


class Faults(StrictModel):
    """Every fault of one trial; empty by default (no fault: nothing is wrapped)."""

    camera: tuple[CameraFault, ...] = ()
    encoders: tuple[EncoderFault, ...] = ()
    timing: TimingFault | None = None

    @property
    def active(self) -> bool:
        """Whether any fault is configured."""
        return bool(self.camera or self.encoders or self.timing is not None)


def faults_field() -> Any:
    """The ``faults`` field of an experiment's config: none by default."""
    return Field(default_factory=Faults, description="sensor and timing faults (none by default)")


def without_default_faults(data: dict[str, Any]) -> dict[str, Any]:
    """``data`` (a config's JSON dump) without its ``faults`` entries, at any depth, that
    hold no fault: a run directory's ``config.json`` stays as it was before faults existed."""
    empty = Faults().model_dump(mode="json")
    out: dict[str, Any] = {}
    for key, value in data.items():
        if key == "faults" and value == empty:
            continue
        out[key] = without_default_faults(value) if isinstance(value, dict) else value
    return out
