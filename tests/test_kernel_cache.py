"""The numba cache is keyed by the kernels' sources: an edit is never served stale.

Numba's own check only compares a cached kernel with its own file, so a caller
in ``_engine.py`` of an edited ``_phases.py`` kernel would be loaded stale.  The
test edits ``_phases.stick_end_phase`` in a temporary copy of the package and
calls ``_engine._slide_end_event`` (which inlines it) through the warm cache.
"""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import stickslip
from stickslip.kernels import cache as _kernel_cache

PKG = Path(stickslip.__file__).resolve().parent

CALL = (
    "import os, stickslip; from stickslip.kernels import engine as e; "
    "md = e.Model(2.0, 0.5, 0.5, 1.5, 1.0, 0.5); "
    "print(e._slide_end_event(md, 0.3, 0.29552020666133955, 0.955336489125606, "
    "0.1, 1.0, True)[2]); print(os.environ['NUMBA_CACHE_DIR'])"
)


def _run(root, cache):
    env = {k: v for k, v in os.environ.items()
           if k not in ("NUMBA_CACHE_DIR", _kernel_cache.BASE_VAR)}
    env.update(PYTHONPATH=str(root), NUMBA_CACHE_DIR=str(cache))
    out = subprocess.run([sys.executable, "-c", CALL], env=env, capture_output=True,
                         text=True, check=True, cwd=root)
    value, cache_dir = out.stdout.split()
    return float(value), Path(cache_dir)


def test_source_key_follows_every_kernel_module(tmp_path):
    pkg = tmp_path / "stickslip"
    shutil.copytree(PKG, pkg, ignore=shutil.ignore_patterns("__pycache__"))
    names = [p.relative_to(pkg).as_posix() for p in _kernel_cache.kernel_sources(pkg)]
    assert {"kernels/engine.py", "kernels/phases.py", "records/_kernel.py"} <= set(names)
    assert "solve/trajectory.py" not in names  # no kernels there: edits do not recompile
    key = _kernel_cache.source_key(pkg)
    assert key == _kernel_cache.source_key(PKG)
    edit = pkg / "solve" / "trajectory.py"
    edit.write_text(edit.read_text() + "\n# edit\n")
    assert _kernel_cache.source_key(pkg) == key
    edit = pkg / "kernels" / "phases.py"
    edit.write_text(edit.read_text() + "\n# edit\n")
    assert _kernel_cache.source_key(pkg) != key


def test_edited_kernel_in_another_module_is_not_served_stale(tmp_path):
    root = tmp_path / "src"
    pkg = root / "stickslip"
    shutil.copytree(PKG, pkg, ignore=shutil.ignore_patterns("__pycache__"))
    cache = tmp_path / "cache"
    before, dir1 = _run(root, cache)
    assert dir1.parent == cache and dir1.name.startswith("kernels-")
    assert any(dir1.rglob("*.nbi"))  # compiled and cached
    # warm cache, unchanged sources: the same directory and value
    again, dir_again = _run(root, cache)
    assert (again, dir_again) == (before, dir1)
    # edit the callee only (_engine.py, the caller's file, is untouched)
    src = (pkg / "kernels" / "phases.py").read_text()
    old = "cos_c\n    return best, boundary, sin_end, cos_end\n"
    assert src.count(old) == 1
    (pkg / "kernels" / "phases.py").write_text(src.replace(
        old, "cos_c\n    return best + 1.0, boundary, sin_end, cos_end\n"))
    after, dir2 = _run(root, cache)
    assert dir2 != dir1
    assert after == before + 1.0


def test_cache_base_set_after_importing_the_package_is_honoured(tmp_path):
    """The workflow imports stickslip, then sets NUMBA_CACHE_DIR: the kernels key from it."""
    code = ("import os, stickslip, stickslip.workflow; "
            f"os.environ.setdefault('NUMBA_CACHE_DIR', {str(tmp_path)!r}); "
            "import numba; from stickslip.kernels import engine as _engine; "
            "print(os.environ['NUMBA_CACHE_DIR']); print(numba.config.CACHE_DIR)")
    env = {k: v for k, v in os.environ.items()
           if k not in ("NUMBA_CACHE_DIR", _kernel_cache.BASE_VAR)}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                         text=True, check=True).stdout.split()
    expected = str(tmp_path / ("kernels-" + _kernel_cache.source_key()))
    assert out == [expected, expected]


def test_every_kernel_module_keys_the_cache_before_numba_loads():
    """A kernel module that imported numba first could cache its kernels unkeyed."""
    for path in _kernel_cache.kernel_sources():
        src = path.read_text()
        key = src.find("_configure_cache()")
        assert key >= 0, f"{path.name} does not call _kernel_cache.configure"
        first_numba = min(i for i in (src.find("from numba"), src.find("import numba"))
                          if i >= 0)
        assert key < first_numba, f"{path.name} imports numba before keying the cache"


def test_a_compile_event_of_a_function_without_a_module_is_not_ours():
    """numbalsoda compiles cfuncs whose ``__module__`` is None: the listener must not fail."""
    import types

    from stickslip.kernels import cache as _kernel_cache

    def f():
        return 1

    f.__module__ = None
    ev = types.SimpleNamespace(data={"dispatcher": types.SimpleNamespace(py_func=f)})
    assert _kernel_cache._ours(ev) is False
    assert _kernel_cache._ours(types.SimpleNamespace(data=None)) is False
    g = types.SimpleNamespace(py_func=_kernel_cache.configure)
    assert _kernel_cache._ours(types.SimpleNamespace(data={"dispatcher": g})) is True
