"""Plotting: the only place that draws (matplotlib imported lazily, inside functions).

Results plot themselves: ``result.plot()`` forwards to a function of this
package and returns a :class:`PlotHandle` — a python-control ``ControlPlot``
whose ``axes`` is always 2-D (``handle.axes[0, 0]``), whose ``lines[i, j]`` are
the artists drawn on ``axes[i, j]``, with ``savefig(path)`` (replacing an existing image, as matplotlib
does; ``overwrite=False`` refuses it).
Plots draw what the results carry and compute nothing themselves.  One module
per kind of picture:

* :mod:`.handle` — :class:`PlotHandle` and the axes helpers;
* :mod:`.labels` — point labels kept apart by a deterministic repel;
* :mod:`.curves` — the report's ``V_cr(Y1)`` scheme; :mod:`.bifurcation` — amplitude
  against speed; :mod:`.describing` — ``N(A)``; :mod:`.nyquist` — ``G(j omega)`` and
  ``-1/N``; :mod:`.orbits` — periodic orbits and branches; :mod:`.time_domain` —
  simulations; :mod:`.flange` — the Law & Brand study; :mod:`.geometry` — profiles,
  contact and conicity.
"""

from .handle import PlotHandle
from .labels import point_label, repel_labels

__all__ = ["PlotHandle", "point_label", "repel_labels"]
