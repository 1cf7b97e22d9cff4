"""Planar finger and rolling-contact kinematics (section 2 of Dynamic In-Hand Regrasping Using a
High-Speed Robot Hand and High-Speed Vision).

:class:`PlanarFinger` is the Rust finger of ``regrasp_kinematics``: forward kinematics,
the rolling-contact matrix A (eqs. 4-8), det A (eq. 11), the inverse solution (eq. 10),
rotation in place (eq. 13) and the singular theta2 for a given theta_F. Radians and
metres throughout.

Where the paper and its own equations disagree (the singular theta2 at theta_F = 90 deg:
the paper says 7.62 deg, eq. 11 gives 13.11 deg), this module follows the equations;
see :func:`regrasp.singularity.paper_discrepancy`.
"""

from regrasp._native import PlanarFinger

__all__ = ["PlanarFinger"]
