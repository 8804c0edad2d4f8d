// trigrasp.quality and trigrasp.quality_of_wrenches: batches of Q, one grasp per row.
#include <pybind11/numpy.h>

#include <string>
#include <vector>

#include "batch.h"
#include "bindings.h"
#include "cli/flags.h"
#include "cli/plan_common.h"
#include "convert.h"
#include "keywords.h"
#include "trigrasp/error.h"
#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/grasp_quality.h"
#include "trigrasp/mesh/surface_point.h"
#include "trigrasp/quality/quality.h"

namespace trigrasp::python {
namespace {

// Consecutive grasps a thread takes at a time (fewer shared counter updates; the threads still
// share the batch evenly).
constexpr long kChunk = 32;

// "grasp 17: " before a message about one grasp of a batch; nothing for a single grasp.
std::string Where(bool batch, long b) { return batch ? "grasp " + std::to_string(b) + ": " : ""; }

// What quality() and min_mu() compute per grasp.
enum class Score { kQuality, kMinimumFriction };

py::object Scores(Score score, const Mesh& mesh, const py::handle& faces_in,
                  const py::handle& bary_in, double mu, int cone_edges, const std::string& metric,
                  const std::string& evaluator, const py::handle& torque_scale,
                  const std::string& torque_origin, const std::string& contact,
                  const py::handle& torsion, int threads) {
  const IndexArray faces = AsIndexArray(faces_in, "faces");
  const DoubleArray bary = AsDoubleArray(bary_in, "bary");
  const bool batch = faces.ndim() == 2;
  RequireShape(faces.ndim() == 1 || faces.ndim() == 2, faces, "faces", "(n,) or (B, n)");
  const long B = batch ? faces.shape(0) : 1;
  const long n = faces.shape(faces.ndim() - 1);
  RequireShape(bary.ndim() == faces.ndim() + 1 && bary.shape(bary.ndim() - 1) == 2 &&
                   bary.shape(bary.ndim() - 2) == n && (!batch || bary.shape(0) == B),
               bary, "bary", batch ? "(B, n, 2) for faces (B, n)" : "(n, 2) for faces (n,)");
  if (n < 1) throw InputError("faces: a grasp needs at least one contact");

  // The model as the planner builds it from these keywords, with the command's messages.
  cli::PlanSetup setup;
  GraspModel model;
  QualityOptions options;
  try {
    const cli::FlagTable flags(cli::PlanFlags(&setup, cli::PlanCommand::kPlan));
    Argv argv;
    argv.Add("--mu", mu);
    argv.Add("--cone-edges", static_cast<long long>(cone_edges));
    argv.Add("--metric", metric);
    argv.Add("--evaluator", evaluator);
    argv.Add("--torque-scale", TorqueScaleText(torque_scale));
    argv.Add("--torque-origin", torque_origin);
    argv.Add("--contact", contact);
    if (!torsion.is_none()) argv.Add("--torsion", TorsionText(torsion));
    argv.Add("--threads", static_cast<long long>(threads));
    flags.Parse(argv.items);
    cli::ValidatePlanSetup(setup, flags);
    model = cli::MakeGraspModel(mesh.mesh(), setup);
    std::string why;  // checked once here, not per grasp (a torsion out of range for this rho)
    flags.Require(model.IsValid(&why), why);
  } catch (const InputError& e) {
    throw InputError(KeywordMessage(e.what()));
  }
  options = GraspQualityOptions(model, setup.options.metric, setup.options.evaluator);

  // Every point checked once, here, so that the batch meets no bad input.
  const TriangleMesh& tm = mesh.mesh();
  const std::int64_t* f = faces.data();
  const double* a = bary.data();
  for (long b = 0; b < B; ++b) {
    for (long i = 0; i < n; ++i) {
      const std::int64_t face = f[b * n + i];
      SurfacePoint p;
      p.face = face >= 0 && face < tm.num_faces() ? static_cast<int>(face) : -1;
      p.alpha1 = a[2 * (b * n + i)];
      p.alpha2 = a[2 * (b * n + i) + 1];
      try {
        if (p.face < 0) {
          throw InputError("surface point: face " + std::to_string(face) + " out of range (" +
                           std::to_string(tm.num_faces()) + " faces)");
        }
        p.Validate(tm);
      } catch (const InputError& e) {
        throw InputError(Where(batch, b) + "contact " + std::to_string(i) + ": " + e.what());
      }
    }
  }

  py::array_t<double> q(std::vector<py::ssize_t>{B});
  double* out = q.mutable_data();
  RunInterruptible(B, setup.options.threads, kChunk, [&](long b) {
    thread_local std::vector<Contact> contacts;  // one per thread, not one per grasp
    contacts.resize(n);
    for (long i = 0; i < n; ++i) {
      SurfacePoint p;
      p.face = static_cast<int>(f[b * n + i]);
      p.alpha1 = a[2 * (b * n + i)];
      p.alpha2 = a[2 * (b * n + i) + 1];
      contacts[i].p = p.Position(tm);
      contacts[i].n_out = tm.face_normals().row(p.face).transpose();
    }
    try {
      out[b] = score == Score::kQuality
                   ? EvaluateQuality(ContactWrenches(contacts, model), options).q
                   : MinimumFriction(contacts, model, options.metric, options.evaluator);
    } catch (const InputError& e) {
      throw InputError(Where(batch, b) + e.what());
    }
  });
  if (!batch) return py::float_(out[0]);
  return std::move(q);
}

py::object QualityOfWrenches(const py::handle& W_in, const std::string& metric,
                             const std::string& evaluator, int group_size, int threads) {
  const DoubleArray W = AsDoubleArray(W_in, "W");
  const bool batch = W.ndim() == 3;
  RequireShape((W.ndim() == 2 || W.ndim() == 3) && W.shape(W.ndim() - 2) == 6, W, "W",
               "(6, k) or (B, 6, k)");
  const long B = batch ? W.shape(0) : 1;
  const long k = W.shape(W.ndim() - 1);
  QualityOptions options;
  options.metric = ParseMetric(metric);
  options.evaluator = ParseEvaluator(evaluator);
  options.group_size = group_size;
  if (threads < 0) throw InputError("threads must be non-negative, got " + std::to_string(threads));

  py::array_t<double> q(std::vector<py::ssize_t>{B});
  double* out = q.mutable_data();
  const double* w = W.data();
  RunInterruptible(B, threads, kChunk, [&](long b) {
    // Row-major (6, k) in the array: entry (r, j) of grasp b at (b * 6 + r) * k + j.
    const Wrenches one =
        Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>>(w + b * 6 * k,
                                                                                    6, k);
    try {
      out[b] = EvaluateQuality(one, options).q;
    } catch (const InputError& e) {
      throw InputError(Where(batch, b) + e.what());
    }
  });
  if (!batch) return py::float_(out[0]);
  return std::move(q);
}

}  // namespace

void BindQuality(py::module_& m) {
  const cli::PlanSetup d;
  m.def(
      "quality",
      [](const Mesh& mesh, const py::handle& faces, const py::handle& bary, double mu,
         int cone_edges, const std::string& metric, const std::string& evaluator,
         const py::handle& torque_scale, const std::string& torque_origin,
         const std::string& contact, const py::handle& torsion, int threads) {
        return Scores(Score::kQuality, mesh, faces, bary, mu, cone_edges, metric, evaluator,
                      torque_scale, torque_origin, contact, torsion, threads);
      },
      R"(Ferrari-Canny Q of grasps given by their faces and barycentric coordinates.

quality(mesh, faces, bary, *, mu=0.5, cone_edges=8, ...) -> (B,) float64, or a float

The grasps
    mesh           a Mesh (trigrasp.load or trigrasp.Mesh)
    faces          (B, n) integer: grasp b's contact i lies on face faces[b, i]; or (n,)
    bary           (B, n, 2): its barycentric coordinates (alpha1, alpha2); or (n, 2)

The grasp model
    mu, cone_edges, metric, torque_scale, torque_origin, contact, torsion
                   as in plan(), with its defaults: the same model, so Q of plan()'s
                   contacts is its q

The evaluation
    evaluator      "fast" (exact, default) or "qhull" (the reference)
    threads        0 (default): all cores; the values do not depend on it

Q is what `trigrasp quality --mesh MESH` computes for {"contacts": [{"face", "bary"}, ...]}
lines. Every point is checked first (face in range, coordinates finite and inside the triangle
to 1e-4): ValueError "grasp b: contact i: ..." otherwise. The GIL is released; Ctrl-C raises
KeyboardInterrupt within a few grasps.)",
      py::arg("mesh"), py::arg("faces"), py::arg("bary"), py::kw_only(), py::arg("mu") = d.mu,
      py::arg("cone_edges") = d.cone_edges,
      py::arg("metric") = std::string(MetricName(d.options.metric)),
      py::arg("evaluator") = std::string(EvaluatorName(d.options.evaluator)),
      py::arg("torque_scale") = d.torque_scale,
      py::arg("torque_origin") = std::string(TorqueOriginName(d.torque_origin)),
      py::arg("contact") = std::string(ContactTypeName(d.contact)), py::arg("torsion") = py::none(),
      py::arg("threads") = d.options.threads);
  m.def(
      "min_mu",
      [mu = d.mu](const Mesh& mesh, const py::handle& faces, const py::handle& bary, int cone_edges,
                  const std::string& metric, const std::string& evaluator,
                  const py::handle& torque_scale, const std::string& torque_origin,
                  const std::string& contact, const py::handle& torsion, int threads) {
        return Scores(Score::kMinimumFriction, mesh, faces, bary, mu, cone_edges, metric, evaluator,
                      torque_scale, torque_origin, contact, torsion, threads);
      },
      R"(The smallest friction coefficient at which each grasp is in force closure.

min_mu(mesh, faces, bary, *, cone_edges=8, ...) -> (B,) float64, or a float

The score GraspNet-1Billion labels grasps with: for each grasp, the smallest mu in [0, 10] with
Q > 0 under the model of quality() with that mu, by bisection on the exact evaluator to 1e-4; 0
when the grasp closes without friction, inf when no mu up to 10 closes it. As
`trigrasp quality --min-mu`.

The grasps
    mesh, faces, bary
                   as in quality()

The grasp model
    cone_edges, metric, torque_scale, torque_origin, contact, torsion
                   as in plan(), with its defaults (mu is what is sought)

The evaluation
    evaluator      "fast" (exact, default) or "qhull" (the reference)
    threads        0 (default): all cores; the values do not depend on it)",
      py::arg("mesh"), py::arg("faces"), py::arg("bary"), py::kw_only(),
      py::arg("cone_edges") = d.cone_edges,
      py::arg("metric") = std::string(MetricName(d.options.metric)),
      py::arg("evaluator") = std::string(EvaluatorName(d.options.evaluator)),
      py::arg("torque_scale") = d.torque_scale,
      py::arg("torque_origin") = std::string(TorqueOriginName(d.torque_origin)),
      py::arg("contact") = std::string(ContactTypeName(d.contact)), py::arg("torsion") = py::none(),
      py::arg("threads") = d.options.threads);
  const QualityOptions q;
  m.def("quality_of_wrenches", &QualityOfWrenches,
        R"(Ferrari-Canny Q of the convex hull of wrenches.

quality_of_wrenches(W, *, metric="l1", evaluator="fast", group_size=8, threads=0) -> float, or (B,)

The grasps
    W           (6, k): the wrenches as columns [f; tau], Q of their hull; or (B, 6, k), a batch

The grasp model
    metric      "l1" (default): the hull of the columns; "linf": the Minkowski sum of groups
                of group_size consecutive columns (one group a contact)
    group_size  linf: the columns of one contact, a divisor of k (default 8)

The evaluation
    evaluator   "fast" (exact, default) or "qhull" (the reference)
    threads     0 (default): all cores

As `trigrasp quality` on {"wrenches": ...} lines: Q > 0 is the radius of the largest ball about
the origin inside the hull, Q < 0 minus the origin's distance to it. ValueError with the
library's message ("grasp b: " first in a batch) for a non-finite entry, too many wrenches
(at most 4096) or a group size that does not divide k.)",
        py::arg("W"), py::kw_only(), py::arg("metric") = std::string(MetricName(q.metric)),
        py::arg("evaluator") = std::string(EvaluatorName(q.evaluator)),
        py::arg("group_size") = q.group_size, py::arg("threads") = 0);
}

}  // namespace trigrasp::python
