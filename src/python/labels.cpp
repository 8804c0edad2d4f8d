// trigrasp.load_labels and the conversions of labelled jaw grasps to the conventions of ACRONYM
// and GraspNet-1Billion (docs/formats.md, "Label folders" and "Grasp frames"). Plain Python over
// h5py and numpy: reading a labels file needs nothing of the library, and h5py stays an optional
// import that only these functions make.
#include <pybind11/eval.h>

#include "bindings.h"

namespace trigrasp::python {

namespace {

constexpr const char* kSource = R"PY(
def load_labels(path):
    """load_labels(path) -> dict

    One object's labels (`trigrasp label`'s OUT/objects/NAME.h5) as numpy arrays and Python
    values: {"grasps": {name: array}, "object": {name: value or array}, "settings": {...},
    "index": {...}, "grasps_info": {...}, "format_version": int}. Needs h5py (Debian's
    python3-h5py).

    Or a label folder's index (OUT, or OUT/index.jsonl) as columns, one entry per object in
    the index's order: {field: numpy array}, numbers as int64 (float64 when one is missing or
    not an integer), booleans as bool, strings as object arrays (None where a line has none).

    A value that is missing is NaN, whether the file holds NaN (HDF5) or null (JSON, which has
    no NaN), and for a number a line leaves out."""
    import os
    import numpy as np

    if os.path.isdir(path) or str(path).endswith(".jsonl"):
        return _load_index(os.path.join(path, "index.jsonl") if os.path.isdir(path) else path)
    try:
        import h5py
    except ImportError as e:
        raise ImportError("trigrasp.load_labels needs h5py (apt-get install python3-h5py or "
                          "pip install h5py)") from e

    def attributes(obj):
        out = {}
        for key, value in obj.attrs.items():
            if isinstance(value, bytes):
                value = value.decode("utf-8")
            elif isinstance(value, np.generic):
                value = value.item()
            out[key] = value
        return out

    with h5py.File(path, "r") as f:
        if f.attrs.get("format") != "trigrasp-labels":
            raise ValueError("%s: not a trigrasp labels file" % path)
        labels = {"format_version": int(f.attrs["format_version"])}
        labels["grasps"] = {k: v[()] for k, v in f["grasps"].items()}
        labels["grasps_info"] = attributes(f["grasps"])
        labels["object"] = attributes(f["object"])
        labels["object"].update({k: v[()] for k, v in f["object"].items()})
        labels["settings"] = attributes(f["settings"])
        labels["index"] = attributes(f["index"])
    return labels


def _load_index(path):
    """A label folder's index.jsonl as columns (load_labels)."""
    import json
    import numpy as np

    with open(path, encoding="utf-8") as f:
        lines = [json.loads(text) for text in f if text.strip()]
    fields = []
    for line in lines:
        fields += [k for k in line if k not in fields]
    columns = {}
    for field in fields:
        values = [line.get(field) for line in lines]
        present = [v for v in values if v is not None]
        if present and all(isinstance(v, bool) for v in present) and len(present) == len(values):
            columns[field] = np.array(values, dtype=bool)
        elif present and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                             for v in present):
            if len(present) == len(values) and all(isinstance(v, int) for v in present):
                columns[field] = np.array(values, dtype=np.int64)
            else:
                columns[field] = np.array([np.nan if v is None else v for v in values],
                                          dtype=np.float64)
        else:
            columns[field] = np.array(values, dtype=object)
    return columns


# ACRONYM's Franka gripper frame: the same axes (x closing, z approach), its origin at the hand's
# base, the fingers from z = 0.066 to 0.11217; trigrasp's origin (the contacts' midpoint) is at
# the middle of the fingers.
ACRONYM_FINGER_MIDDLE = 0.5 * (0.0659999996 + 0.112169998)


def to_acronym(transforms, offset=ACRONYM_FINGER_MIDDLE):
    """to_acronym(transforms, offset=0.0891) -> (N, 4, 4)

    trigrasp's jaw poses (grasps/transforms) as ACRONYM's gripper transforms: moved back along
    the approach (z) by `offset`."""
    import numpy as np
    T = np.array(transforms, dtype=float, copy=True)
    T[..., :3, 3] -= offset * T[..., :3, 2]
    return T


def from_acronym(transforms, offset=ACRONYM_FINGER_MIDDLE):
    """from_acronym(transforms, offset=0.0891) -> (N, 4, 4): the inverse of to_acronym."""
    import numpy as np
    T = np.array(transforms, dtype=float, copy=True)
    T[..., :3, 3] += offset * T[..., :3, 2]
    return T


def to_graspnet(labels, object_id=0, height=0.02, depth=0.02, max_mu=1.0):
    """to_graspnet(labels, object_id=0, height=0.02, depth=0.02, max_mu=1.0) -> (N, 17)

    The jaw grasps of load_labels(path) (or of its "grasps" dict) as GraspNet-1Billion's grasp
    array, one row per grasp: score, width, height, depth, rotation (3 x 3, row-major), translation
    (3), object_id. GraspNet's frame has x the approach and y the closing axis (its rotation's
    columns are trigrasp's z, x, y); its translation is where the fingers enter, `depth` before
    the fingertips, so trigrasp's contact midpoint sits depth / 2 along the approach from it. The
    score is GraspNet's, 1.1 - min_mu, for a grasp that closes with mu <= max_mu; 0 otherwise
    (also for a grasp flagged in collision)."""
    import numpy as np
    g = labels["grasps"] if "grasps" in labels else labels
    T = np.asarray(g["transforms"], dtype=float)
    n = T.shape[0]
    R = T[:, :3, :3]
    Rg = np.stack([R[:, :, 2], R[:, :, 0], R[:, :, 1]], axis=2)
    t = T[:, :3, 3] - 0.5 * depth * R[:, :, 2]
    mu = np.asarray(g["min_mu"], dtype=float)
    ok = np.isfinite(mu) & (mu <= max_mu)
    if "collision_free" in g:
        ok &= np.asarray(g["collision_free"]).astype(bool)
    score = np.where(ok, 1.1 - np.where(ok, mu, 0.0), 0.0)
    out = np.zeros((n, 17))
    out[:, 0] = score
    out[:, 1] = np.asarray(g["width"], dtype=float)
    out[:, 2] = height
    out[:, 3] = depth
    out[:, 4:13] = Rg.reshape(n, 9)
    out[:, 13:16] = t
    out[:, 16] = object_id
    return out


def from_graspnet(array, depth=None):
    """from_graspnet(array) -> (N, 4, 4): trigrasp's jaw poses of GraspNet grasp rows (the
    inverse of to_graspnet's pose; each row's own depth unless `depth` is given)."""
    import numpy as np
    a = np.atleast_2d(np.asarray(array, dtype=float))
    Rg = a[:, 4:13].reshape(-1, 3, 3)
    d = a[:, 3] if depth is None else np.full(len(a), float(depth))
    T = np.tile(np.eye(4), (len(a), 1, 1))
    T[:, :3, 0] = Rg[:, :, 1]
    T[:, :3, 1] = Rg[:, :, 2]
    T[:, :3, 2] = Rg[:, :, 0]
    T[:, :3, 3] = a[:, 13:16] + 0.5 * d[:, None] * Rg[:, :, 0]
    return T
)PY";

}  // namespace

void BindLabels(py::module_& m) { py::exec(kSource, m.attr("__dict__")); }

}  // namespace trigrasp::python
