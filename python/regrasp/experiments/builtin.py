"""Registers the project's own strategies: one line each."""

from regrasp.experiments.registry import register

# Each strategy's experiment plug-in is registered here, e.g.
#   from regrasp.experiments.inhand.experiment import InHand
#   register(InHand())
__all__ = ["register"]
