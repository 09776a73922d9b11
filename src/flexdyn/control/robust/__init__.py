"""Robust stability of the launch-vehicle loop over structured real uncertainty (mu), a delay by a complex cover.

The room's map:

* :mod:`.uncertain` -- uncertain parameters named as in the vehicle file
  (``flight.frequencies[1]``, ``flight.normal_force`` ...), their bounds
  (symmetric or not) and the normalisation ``p = p0 + c d / (1 - e d)``, ``|d| <= 1``;
  direct substitution of values into the frozen point and the control law;
* :mod:`.lft` -- the loop as a linear fractional transformation ``M(s)`` with
  ``w = Delta z``, built with the fewest repetitions of each parameter found
  (stated per parameter), checked against the nominal loop and direct substitution;
* :mod:`.mu` -- mixed real/complex mu bounds of a matrix: the D-G upper bound of
  Fan, Tits and Doyle (1991), the lower bound by a real-spectral-radius search;
* :mod:`.frequency` -- the frequency search that is guaranteed between its points
  (a certificate at each point, extended by an explicit bound of ``M``'s change);
* ``control.robust.delaycover`` -- the delay's change covered by a complex dynamic uncertainty
  (the rational cover proved at every frequency); ``control.robust.lftdelay`` -- the loop open at
  its delay, closed by a real delay's own Pade approximant;
* :mod:`.worstcase` -- worst-case gain of the wind-to-attitude/gimbal channel: the worst
  found and its skewed-mu upper bound;
* :mod:`.margin` -- :func:`robust_margin` and :func:`robust_across_flight`, the
  destabilising perturbation verified by closed-loop eigenvalues at 0.99 and 1.01
  of the margin.

Layer: control. Imports numpy, scipy, python-control and flexdyn's numerics,
structures, sensing and control modules; never ``flexdyn.app``.
"""

from flexdyn.control.robust.margin import (
    RobustMargin,
    RobustReport,
    robust_across_flight,
    robust_margin,
)
from flexdyn.control.robust.mu import MuBound, mu_lower_bound, mu_upper_bound
from flexdyn.control.robust.uncertain import UncertainParameter, UncertainSpec, resolve

__all__ = [
    "MuBound",
    "RobustMargin",
    "RobustReport",
    "UncertainParameter",
    "UncertainSpec",
    "mu_lower_bound",
    "mu_upper_bound",
    "resolve",
    "robust_across_flight",
    "robust_margin",
]
