"""Global grasp planning on triangle meshes: every command of the `trigrasp` command line.

    mesh = trigrasp.load("part.stl")              # or trigrasp.Mesh(V, F)
    r = trigrasp.plan(mesh, fingers=4, mu=0.5, seed=1)
    r.q, r.force_closure, r.faces, r.bary, r.points, r.normals, r.to_dict()
    j = trigrasp.plan_jaw(mesh, max_width=0.08)   # j.width, j.approach, j.pose
    s = trigrasp.sample(mesh, 1000)               # the random-sampling baseline
    q = trigrasp.quality(mesh, faces, bary)       # (B, n), (B, n, 2) -> (B,)
    mu = trigrasp.min_mu(mesh, faces, bary)       # (B,) smallest friction for force closure
    q = trigrasp.quality_of_wrenches(W)           # (6, k) -> float, (B, 6, k) -> (B,)
    html = trigrasp.view(mesh, r)                 # the page of `trigrasp view`; out=FILE writes it
    s = trigrasp.smooth("part.off")               # the Ipopt baseline on the mesh's patches
    c = trigrasp.plan_cloud(from_mesh="part.off") # a point cloud with PCL normals
    trigrasp.label("meshes/", out="labels")       # HDF5 labels of a data set
    L = trigrasp.load_labels("labels/objects/part.off.h5")  # one object's labels (h5py)

The same planners, defaults and records as the command line (to_dict() is the command's record);
a bad value raises ValueError with the command's message, its keyword first, and a keyword a
function does not take raises TypeError naming the nearest one.

`import trigrasp` needs numpy alone. smooth (Ipopt), plan_cloud (PCL) and label (HDF5) are
extension modules of their own, imported when they are first called (or their help is read); a
build without one of those libraries still imports, and its function raises ImportError naming
what is missing.
"""

import ctypes
import importlib

from trigrasp import _build
from trigrasp._core import (Mesh, Result, __version__, from_acronym, from_graspnet, load,
                            load_labels, min_mu, plan, plan_jaw, quality, quality_of_wrenches,
                            sample, simulate, to_acronym, to_graspnet, view)

__all__ = ["Mesh", "Result", "load", "plan", "plan_jaw", "sample", "quality", "min_mu",
           "quality_of_wrenches", "view", "smooth", "plan_cloud", "label", "load_labels",
           "to_acronym", "from_acronym", "to_graspnet", "from_graspnet", "simulate"]


class _Deferred:
    """A function of an extension module that is imported when first called: its library is
    loaded then, not by `import trigrasp`."""

    def __init__(self, name, module, library, build_option, preload=()):
        self.__name__ = self.__qualname__ = name
        self.__module__ = "trigrasp"
        self._module = module
        self._library = library
        self._build_option = build_option
        self._preload = preload
        self._function = None

    def _load(self):
        if self._function is None:
            try:
                for path in self._preload:
                    ctypes.CDLL(path, mode=ctypes.RTLD_GLOBAL)
                module = importlib.import_module("trigrasp." + self._module)
            except ModuleNotFoundError as e:
                if e.name != "trigrasp." + self._module:
                    raise
                raise ImportError(
                    "trigrasp.%s needs %s, and this build of trigrasp has no trigrasp.%s (%s was "
                    "off or %s was not found when it was built)"
                    % (self.__name__, self._library, self._module, self._build_option,
                       self._library)) from None
            except (ImportError, OSError) as e:
                raise ImportError("trigrasp.%s needs %s, which cannot be loaded: %s"
                                  % (self.__name__, self._library, e)) from None
            self._function = getattr(module, self.__name__)
        return self._function

    def __call__(self, *args, **kwargs):
        return self._load()(*args, **kwargs)

    @property
    def __doc__(self):
        try:
            return self._load().__doc__
        except ImportError as e:
            return "%s(...): not available in this build.\n\n%s" % (self.__name__, e)

    def __repr__(self):
        return "<function trigrasp.%s (%s)>" % (self.__name__, self._library)


smooth = _Deferred("smooth", "_smooth", "Ipopt", "TRIGRASP_BUILD_SMOOTH",
                   _build.SMOOTH_PRELOAD)
plan_cloud = _Deferred("plan_cloud", "_cloud", "PCL", "TRIGRASP_BUILD_CLOUD")
label = _Deferred("label", "_label", "HDF5", "TRIGRASP_BUILD_LABEL")
