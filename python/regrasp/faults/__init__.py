"""Sensor and timing faults injected into a trial's lockstep loop.

* :mod:`.spec`: the ``[faults]`` table every experiment's config accepts (one model for
  all): camera frames dropped, frozen or NaN over a span, encoder spikes and stuck
  counts, control ticks that overrun their budget;
* :mod:`.sensors`: the wrappers that apply them to a camera and an encoder bank;
* :mod:`.timing`: the control task's tick timing under a timing fault.

Above this package, :mod:`regrasp.experiments.fault_session` holds one trial's faults
(the wrappers, the tick timing for :class:`~regrasp.experiments.lockstep.Lockstep`, the
refused ticks, the metrics they add) and :mod:`regrasp.experiments.fault_campaign`
runs ``regrasp run NAME --faults FILE``. This package imports only :mod:`regrasp.core`
and :mod:`regrasp.rtloop`.

With no fault configured nothing is wrapped and a trial runs exactly as before.
"""

from regrasp.faults.spec import CameraFault, EncoderFault, Faults, TimingFault

__all__ = ["CameraFault", "EncoderFault", "Faults", "TimingFault"]
