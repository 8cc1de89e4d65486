"""The module names of the flat layout, kept importable after the layers became folders.

``import stickslip.classification`` (and every other name of :data:`MOVED`) returns the
module at its new place, :mod:`stickslip.analysis.classification`: the same module
object, so monkeypatching and ``isinstance`` keep working.  Found lazily by a meta-path
finder, so importing :mod:`stickslip` loads none of them.
"""

from __future__ import annotations

import importlib
import importlib.util
import sys

#: old module (under ``stickslip.``) -> its place in the layers
MOVED = {
    "_damped_engine": "kernels.damped_engine", "_damped_phases": "kernels.damped_phases",
    "_engine": "kernels.engine", "_phases": "kernels.phases", "_kernel_cache": "kernels.cache",
    "_lyapunov": "kernels.lyapunov", "_recurrence": "kernels.recurrence",
    "params": "model.params", "system": "model.system", "metadata": "model.metadata",
    "io": "model.io", "_extras": "model.extras",
    "trajectory": "solve.trajectory", "sweep": "solve.sweep", "strobe_map": "solve.strobe_map",
    "classification": "analysis.classification", "basins": "analysis.basins",
    "relabel": "analysis.relabel",
    "attractor_plots": "paper.attractor_plots", "maps": "analysis.maps",
    "comparison": "paper.comparison", "scenes": "paper.scenes", "claims": "paper.claims",
    "plotting": "paper.plotting", "damped_studies": "paper.beyond",
    "baselines": "peers.baselines", "trade_study": "peers.trade_study",
}


# duck-typed loader and finder: subclassing importlib.abc would import importlib.resources
# (~25 ms), a third of `import stickslip`, for every job and CLI call
class _Alias:
    def __init__(self, target):
        self.target = target

    def create_module(self, spec):
        return importlib.import_module(self.target)

    def exec_module(self, module):  # already executed at its new place
        pass


class MovedModuleFinder:
    """Resolve ``stickslip.<old name>`` to its module in the layer folders."""

    def find_spec(self, fullname, path=None, target=None):
        pkg, _, leaf = fullname.partition(".")
        if pkg != "stickslip" or leaf not in MOVED:
            return None
        return importlib.util.spec_from_loader(fullname, _Alias(f"stickslip.{MOVED[leaf]}"))


def lazy_exports(package, table):
    """``__getattr__`` and ``__dir__`` for a package whose names load on first use.

    ``table`` maps a public name to the submodule (relative to ``package``) defining it;
    a loaded name is cached in the package's namespace.
    """

    def __getattr__(name):
        if name in table:
            module = sys.modules[package]
            obj = getattr(importlib.import_module(f"{package}.{table[name]}"), name)
            setattr(module, name, obj)
            return obj
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    def __dir__():
        return list(getattr(sys.modules[package], "__all__", sorted(table)))

    return __getattr__, __dir__


def install():
    """Put the finder on ``sys.meta_path`` once."""
    if not any(isinstance(f, MovedModuleFinder) for f in sys.meta_path):
        sys.meta_path.append(MovedModuleFinder())
