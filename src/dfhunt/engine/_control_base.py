"""python-control's describing-function base class, bound without importing python-control.

Every dfhunt block is a :class:`control.DescribingFunctionNonlinearity`, so that
:func:`control.describing_function` and its plots accept it.  Importing python-control
costs seconds (it imports ``scipy.signal`` and ``matplotlib.pyplot``), which a command that
never touches a python-control object should not pay.  So :class:`Block
<dfhunt.engine.block.Block>` derives from :class:`DescribingFunctionBase`, a stand-in with
python-control's interface, and the stand-in is replaced by python-control's class in the
bases of every class that derives from it (:func:`bind`):

* at once, when python-control is already imported;
* otherwise right after python-control's first import, whoever imports it (a
  :data:`sys.meta_path` finder that only watches for the top-level ``control`` package and
  then removes itself).

From then on ``isinstance(block, control.DescribingFunctionNonlinearity)`` holds for every
block, made before or after.  dfhunt's own uses of python-control (plants as
``control.StateSpace``, plot handles) import it where they need it.
"""

from __future__ import annotations

import importlib.abc
import sys

__all__ = ["DescribingFunctionBase", "rebase_on_import", "bind", "is_bound"]

_TARGET = "control"


class DescribingFunctionBase:
    """Stand-in for :class:`control.DescribingFunctionNonlinearity` until python-control loads.

    The same interface (``__call__``, ``describing_function``, ``_isstatic``); subclasses
    override all three.  Directly below the stand-in, a class's base is replaced by
    python-control's class when python-control is imported (module docstring).
    """

    def __init__(self):
        pass

    def __call__(self, A):
        raise NotImplementedError("__call__() not implemented for this function")

    def describing_function(self, A):
        raise NotImplementedError("describing function not implemented for this function")

    def _isstatic(self):
        return False


#: Classes deriving directly from the stand-in, rebased by :func:`bind`.
_CLIENTS: list = []


def rebase_on_import(cls):
    """Class decorator: rebase ``cls`` (a direct subclass of the stand-in) on python-control's class."""
    if cls.__bases__ != (DescribingFunctionBase,):
        raise TypeError(f"{cls.__name__} must derive from DescribingFunctionBase alone")
    _CLIENTS.append(cls)
    if _TARGET in sys.modules and hasattr(sys.modules[_TARGET], "DescribingFunctionNonlinearity"):
        bind(sys.modules[_TARGET])
    else:
        _install_hook()
    return cls


def bind(control_module) -> None:
    """Put ``control_module.DescribingFunctionNonlinearity`` in the stand-in's place."""
    base = control_module.DescribingFunctionNonlinearity
    for cls in _CLIENTS:
        if cls.__bases__ != (base,):
            cls.__bases__ = (base,)


def is_bound() -> bool:
    """Whether the blocks derive from python-control's class (python-control is imported)."""
    return bool(_CLIENTS) and _CLIENTS[0].__bases__ != (DescribingFunctionBase,)


class _BindingLoader(importlib.abc.Loader):
    """python-control's own loader, followed by :func:`bind` once the package has executed."""

    def __init__(self, loader):
        self._loader = loader

    def create_module(self, spec):
        return self._loader.create_module(spec)

    def exec_module(self, module):
        self._loader.exec_module(module)
        bind(module)

    def __getattr__(self, name):  # resources, get_source, ...: the original loader's
        return getattr(self._loader, name)


class _ControlImportFinder(importlib.abc.MetaPathFinder):
    """Finds nothing itself: wraps the loader of the top-level ``control`` package, once."""

    def find_spec(self, fullname, path, target=None):
        if fullname != _TARGET or path is not None:
            return None
        _remove_hook()
        for finder in list(sys.meta_path):  # the finders that would have found it without us
            find = getattr(finder, "find_spec", None)
            spec = None if find is None else find(fullname, path, target)
            if spec is not None:
                if spec.loader is not None:
                    spec.loader = _BindingLoader(spec.loader)
                return spec
        return None


_HOOK = _ControlImportFinder()


def _install_hook():
    if _HOOK not in sys.meta_path:
        sys.meta_path.insert(0, _HOOK)


def _remove_hook():
    while _HOOK in sys.meta_path:
        sys.meta_path.remove(_HOOK)
