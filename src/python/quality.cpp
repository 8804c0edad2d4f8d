// trigrasp.quality and trigrasp.quality_of_wrenches: batches of Q, one grasp per row.
#include <pybind11/numpy.h>

#include <string>
#include <vector>

#include "app/grasp_scores.h"
#include "batch.h"
#include "bindings.h"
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
                  const py::handle& bary_in, const app::ScoreSetup& setup) {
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

  // The model as the planner builds it from these keywords, checked once here, not per grasp (a
  // torsion out of range for this rho names its keyword: OptionError).
  const GraspModel model = MakeGraspModel(mesh.mesh(), setup.model);
  const QualityOptions options = GraspQualityOptions(model, setup.model.metric, setup.evaluator);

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
  // With robust draws, quality() also gives each grasp's robust scores (as `trigrasp quality
  // --robust` does for line b + 1).
  const bool robust = score == Score::kQuality && setup.robust.samples > 0;
  std::vector<app::RobustScores> robust_scores(robust ? B : 0);
  RunInterruptible(B, setup.threads, kChunk, [&](long b) {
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
      if (robust) {
        const std::vector<app::RobustDraw> draws =
            app::DrawPerturbations(setup.robust, static_cast<int>(n), model.mu, setup.seed,
                                   app::kRobustStream + static_cast<std::uint64_t>(b) + 1);
        robust_scores[b] = app::RobustQuality(tm, nullptr, contacts, model, setup.model.metric,
                                              setup.evaluator, draws);
      }
    } catch (const InputError& e) {
      throw InputError(Where(batch, b) + e.what());
    }
  });
  if (robust) {
    py::array_t<double> pfc(std::vector<py::ssize_t>{B}), mean(std::vector<py::ssize_t>{B}),
        p05(std::vector<py::ssize_t>{B});
    for (long b = 0; b < B; ++b) {
      pfc.mutable_data()[b] = robust_scores[b].pfc;
      mean.mutable_data()[b] = robust_scores[b].q_mean;
      p05.mutable_data()[b] = robust_scores[b].q_p05;
    }
    py::dict scores;
    auto value = [batch](const py::array_t<double>& a) -> py::object {
      if (batch) return a;
      return py::float_(a.data()[0]);
    };
    scores["q"] = value(q);
    scores["pfc"] = value(pfc);
    scores["q_mean"] = value(mean);
    scores["q_p05"] = value(p05);
    scores["samples"] = py::int_(setup.robust.samples);
    return std::move(scores);
  }
  if (!batch) return py::float_(out[0]);
  return std::move(q);
}

py::object QualityOfWrenches(const py::handle& W_in, const app::WrenchScoreSetup& setup) {
  const DoubleArray W = AsDoubleArray(W_in, "W");
  const bool batch = W.ndim() == 3;
  RequireShape((W.ndim() == 2 || W.ndim() == 3) && W.shape(W.ndim() - 2) == 6, W, "W",
               "(6, k) or (B, 6, k)");
  const long B = batch ? W.shape(0) : 1;
  const long k = W.shape(W.ndim() - 1);
  const QualityOptions& options = setup.quality;
  const int threads = setup.threads;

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

const Parameter kMesh = {"mesh", "Mesh", "a Mesh (trigrasp.load or trigrasp.Mesh)", "The grasps"};
const Parameter kFaces = {"faces", "array",
                          "(B, n) integer: grasp b's contact i lies on face faces[b, i]; or (n,)",
                          "The grasps"};
const Parameter kBary = {"bary", "array",
                         "(B, n, 2): its barycentric coordinates (alpha1, alpha2); or (n, 2)",
                         "The grasps"};

const Signature& QualitySignature() {
  static const Signature signature = [] {
    app::ScoreSetup setup;
    return Signature("quality", {kMesh, kFaces, kBary}, app::ScoreTable(&setup),
                     "float | numpy.ndarray | dict");
  }();
  return signature;
}

const Signature& MinMuSignature() {
  static const Signature signature = [] {
    app::ScoreSetup setup;
    return Signature("min_mu", {kMesh, kFaces, kBary},
                     app::ScoreTable(&setup, /*mu=*/false, /*robust=*/false),
                     "float | numpy.ndarray");
  }();
  return signature;
}

const Signature& WrenchSignature() {
  static const Signature signature = [] {
    app::WrenchScoreSetup setup;
    return Signature("quality_of_wrenches",
                     {{"W", "array",
                       "(6, k): the wrenches as columns [f; tau], Q of their hull; or (B, 6, k), "
                       "a batch",
                       "The grasps"}},
                     app::WrenchScoreTable(&setup), "float | numpy.ndarray");
  }();
  return signature;
}

py::object ScoresOf(Score score, const Signature& signature, const std::string& function, bool mu,
                    const py::args& args, const py::kwargs& kwargs) {
  const Call call = signature.Bind(args, kwargs);
  const Mesh& mesh = MeshArgument(call, "mesh", function);
  app::ScoreSetup setup;
  app::OptionTable table = app::ScoreTable(&setup, mu, /*robust=*/mu);
  Signature::Apply(call, &table);
  return Scores(score, mesh, call.parameters.at("faces"), call.parameters.at("bary"), setup);
}

constexpr const char* kQualityIntro =
    R"(Ferrari-Canny Q of grasps given by their faces and barycentric coordinates.

Returns (B,) float64, or a float for one grasp. The grasp model's keywords are plan()'s, with its
defaults: the same model, so Q of plan()'s contacts is its q. Q is what
`trigrasp quality --mesh MESH` computes for {"contacts": [{"face", "bary"}, ...]} lines.

With robust=SAMPLES, returns {"q", "pfc", "q_mean", "q_p05"} (each (B,) float64, or a float for
one grasp) and "samples": the robust scores of docs/formats.md ("Robust scores") under the
perturbations contact_std, mu_std, translation_std and rotation_std; grasp b draws from stream
b + 1 of seed, so that they are `trigrasp quality --mesh MESH --robust SAMPLES --seed S`'s for
line b + 1, on any number of threads.)";

constexpr const char* kQualityOutro =
    R"(Every point is checked first (face in range, coordinates finite and inside the triangle to
1e-4): ValueError "grasp b: contact i: ..." otherwise; ValueError "KEYWORD: ..." for a bad option.
The GIL is released; Ctrl-C raises KeyboardInterrupt within a few grasps.)";

constexpr const char* kMinMuIntro =
    R"(The smallest friction coefficient at which each grasp is in force closure.

Returns (B,) float64, or a float for one grasp. The score GraspNet-1Billion labels grasps with: for
each grasp, the smallest mu in [0, 10] with Q > 0 under the model of quality() with that mu, by
bisection on the exact evaluator to 1e-4; 0 when the grasp closes without friction, inf when no mu
up to 10 closes it. As `trigrasp quality --min-mu`. The grasp model's keywords are plan()'s, with
its defaults (mu is what is sought).)";

constexpr const char* kWrenchIntro = R"(Ferrari-Canny Q of the convex hull of wrenches.

Returns a float, or (B,) float64 for a batch. As `trigrasp quality` on {"wrenches": ...} lines:
Q > 0 is the radius of the largest ball about the origin inside the hull, Q < 0 minus the
origin's distance to it.)";

constexpr const char* kWrenchOutro =
    R"(ValueError with the library's message ("grasp b: " first in a batch) for a non-finite entry, too
many wrenches (at most 4096) or a group size that does not divide k; "KEYWORD: ..." for a bad
option.)";

}  // namespace

void BindQuality(py::module_& m) {
  m.def(
      "quality",
      [](const py::args& args, const py::kwargs& kwargs) {
        return ScoresOf(Score::kQuality, QualitySignature(), "quality", true, args, kwargs);
      },
      QualitySignature().Doc(kQualityIntro, kQualityOutro).c_str());
  m.def(
      "min_mu",
      [](const py::args& args, const py::kwargs& kwargs) {
        return ScoresOf(Score::kMinimumFriction, MinMuSignature(), "min_mu", false, args, kwargs);
      },
      MinMuSignature().Doc(kMinMuIntro, "").c_str());
  m.def(
      "quality_of_wrenches",
      [](const py::args& args, const py::kwargs& kwargs) {
        const Call call = WrenchSignature().Bind(args, kwargs);
        app::WrenchScoreSetup setup;
        app::OptionTable table = app::WrenchScoreTable(&setup);
        Signature::Apply(call, &table);
        return QualityOfWrenches(call.parameters.at("W"), setup);
      },
      WrenchSignature().Doc(kWrenchIntro, kWrenchOutro).c_str());
}

}  // namespace trigrasp::python
