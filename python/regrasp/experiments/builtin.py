"""The project's own strategies, one line each: the registry
(:mod:`regrasp.experiments.registry`) registers them on first use. This module imports
the plug-ins and nothing of the registry, so that the registry sits above them."""

from regrasp.experiments.fourfinger.experiment import FourFingerPlugin
from regrasp.experiments.inhand.experiment import InHandPlugin
from regrasp.experiments.protocol import Experiment
from regrasp.experiments.scoop.experiment import ScoopPlugin
from regrasp.experiments.spin.experiment import SpinPlugin
from regrasp.experiments.throwcatch.experiment import ThrowCatchPlugin

BUILTINS: tuple[Experiment, ...] = (
    InHandPlugin(),
    ThrowCatchPlugin(),
    ScoopPlugin(),
    FourFingerPlugin(),
    SpinPlugin(),
)
