"""Registers the project's own strategies: one line each."""

from regrasp.experiments.fourfinger.experiment import FourFingerPlugin
from regrasp.experiments.inhand.experiment import InHandPlugin
from regrasp.experiments.registry import register
from regrasp.experiments.scoop.experiment import ScoopPlugin
from regrasp.experiments.spin.experiment import SpinPlugin
from regrasp.experiments.throwcatch.experiment import ThrowCatchPlugin

register(InHandPlugin())
register(ThrowCatchPlugin())
register(ScoopPlugin())
register(FourFingerPlugin())
register(SpinPlugin())
