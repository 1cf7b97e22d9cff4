"""Sensor and timing faults injected into a trial's lockstep loop, and the fault campaign.

* :mod:`.spec`: the ``[faults]`` table every experiment's config accepts (one model for
  all): camera frames dropped, frozen or NaN over a span, encoder spikes and stuck
  counts, control ticks that overrun their budget;
* :mod:`.sensors`: the wrappers that apply them to a camera and an encoder bank;
* :mod:`.session`: one trial's faults (the wrappers, the tick timing for
  :class:`~regrasp.experiments.lockstep.Lockstep`, the refused ticks) and the metrics
  they add to the trial's result;
* :mod:`.campaign`: ``regrasp run NAME --faults FILE``: every trial of a subset once per
  named fault, and the table of successes, safe stops, crashes and commands against
  their limits.

With no fault configured nothing is wrapped and a trial runs exactly as before.
"""

from regrasp.faults.spec import CameraFault, EncoderFault, Faults, TimingFault

__all__ = ["CameraFault", "EncoderFault", "Faults", "TimingFault"]
