"""Identification: the mount parameters that reproduce a measured dynamic-stiffness table.

:func:`fit_mount` fits the named fields of a mount to a table read by
:func:`mountctl.io.read_stiffness_csv` and returns a :class:`FitResult` (the fitted mount, 95 %
intervals that include the model's truncation, the misfit against the data's scatter, the
combinations the data determine); :func:`fit_plot` draws measured against fitted.

The steps in order: :mod:`~mountctl.identify.model` (the predicted |K*| and loss angle at a
table's points, parameters in logarithms), :mod:`~mountctl.identify.gradients` (their exact
derivatives by the implicit function theorem on the harmonic balance),
:mod:`~mountctl.identify.residuals` (the residual vector and its Jacobian),
:mod:`~mountctl.identify.fit` (least squares) with :mod:`~mountctl.identify.fit_statistics`
(intervals with the model's truncation, parameters on a bound, the misfit against the data's
scatter, the combinations the data determine), and :mod:`~mountctl.identify.plots`
(measured against fitted). Tuning a design to targets is :mod:`mountctl.design`; sweeps
over many designs are :mod:`mountctl.sweeps`.
"""

from .fit import BoundWarning, FitResult, MisfitWarning, fit_mount
from .plots import fit_plot

__all__ = ["BoundWarning", "FitResult", "MisfitWarning", "fit_mount", "fit_plot"]
