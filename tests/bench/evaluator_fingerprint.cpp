// The fast evaluator's fingerprint: every observable of FastQualityWithFacet (q, force closure,
// the cutoff flag, evaluator, fallback, the facet's normal and offset, the facet's columns, the
// near facets, the degeneracy text, and with `counts` the support queries and facets made) on a
// fixed, seeded set of evaluations, one line each with every double in hexadecimal. The set:
// random grasps of the five paper meshes (3 to 5 fingers, 4, 6 or 8 edges, kL1 and kLinf, seven
// cutoffs about the exact Q and the near facets of two widths, and the public scaled path), thin
// slabs, contacts near a cube's corners, structured point sets, and random sphere and cube grasps
// with their doubled, projected, on-facet and moved variants. It is the proof that a change to
// the evaluator meant to keep its results leaves every one of them the same to the bit: build it
// before and after the change and compare the two outputs byte for byte,
//   build/bin/evaluator_fingerprint [COUNT [COUNTS]] > after.txt; cmp before.txt after.txt
// COUNT (default 2000) sets the number of grasps per paper mesh and the sizes of the other sets
// (400 gives about 27,000 lines); COUNTS=1 adds the queries and facets, which a change that keeps
// the search's path keeps too. The goldens of tests/ pin the results of the commands; this pins
// the evaluator on far more inputs than they can, degenerate ones among them.
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/mesh/load_mesh.h"
#include "trigrasp/mesh/sample_surface.h"
#include "trigrasp/quality/fast_quality.h"
#include "trigrasp/quality/internal/fast_evaluation.h"
#include "trigrasp/quality/internal/validate_input.h"
#include "trigrasp/quality/quality.h"
#include "trigrasp/random.h"

namespace trigrasp {
namespace {

void Print(FILE* f, const char* tag, int g, const QualityResult& r, const std::array<int, 6>* cols,
           const internal::NearFacets* near, bool counts) {
  std::fprintf(f, "%s %d q=%a fc=%d bc=%d ev=%d fb=%d hf=%d off=%a n=", tag, g, r.q,
               r.force_closure, r.below_cutoff, (int)r.evaluator, (int)r.fallback, r.has_facet,
               r.facet_offset);
  for (int k = 0; k < 6; ++k) std::fprintf(f, "%a,", r.facet_normal(k));
  if (cols) {
    std::fprintf(f, " c=");
    for (int c : *cols) std::fprintf(f, "%d,", c);
  }
  if (near) {
    std::fprintf(f, " near=%zu:", near->offsets.size());
    for (size_t i = 0; i < near->offsets.size(); ++i) {
      std::fprintf(f, "%a[", near->offsets[i]);
      for (int k = 0; k < 6; ++k) std::fprintf(f, "%a,", near->normals[i](k));
      std::fprintf(f, "]");
    }
  }
  std::fprintf(f, " d=%s", r.degeneracy.c_str());
  if (counts) std::fprintf(f, " it=%d fa=%d", r.iterations, r.facets);
  std::fprintf(f, "\n");
}

void PrintAll(FILE* f, const std::string& t, int g, const Wrenches& W, bool counts, int group) {
  for (int metric = 0; metric < 2; ++metric) {
    if (metric == 1 &&
        (group <= 0 || W.cols() % group != 0 || std::pow(double(group), W.cols() / group) > 1300))
      continue;
    QualityOptions o;
    o.metric = metric ? Metric::kLinf : Metric::kL1;
    if (group > 0) o.group_size = group;
    std::array<int, 6> cols;
    const std::string tm = t + (metric ? "/linf" : "/l1");
    QualityResult exact;
    try {
      exact = internal::FastQualityWithFacet(W, o, &cols);
    } catch (const std::exception& e) {
      std::fprintf(f, "%s %d throw %s\n", tm.c_str(), g, e.what());
      continue;
    }
    Print(f, (tm + "/exact").c_str(), g, exact, &cols, nullptr, counts);
    const double cuts[] = {
        exact.q * 1.001, exact.q * 0.999, exact.q + 1e-3, exact.q - 1e-3, 0.0, 0.02, 0.06};
    for (int c = 0; c < 7; ++c) {
      o.cutoff = cuts[c];
      try {
        const QualityResult rc = internal::FastQualityWithFacet(W, o, &cols);
        Print(f, (tm + "/cut" + std::to_string(c)).c_str(), g, rc, &cols, nullptr, counts);
      } catch (const std::exception& e) {
        std::fprintf(f, "%s %d throw %s\n", tm.c_str(), g, e.what());
      }
    }
    o.cutoff = -INFINITY;
    for (int w = 0; w < 2; ++w) {
      internal::NearFacets near;
      near.max_count = w ? 8 : 64;
      near.width = w ? 0.02 * W.colwise().norm().maxCoeff() : 2.0 * W.colwise().norm().maxCoeff();
      try {
        const QualityResult rn = internal::FastQualityWithFacet(W, o, nullptr, &near);
        Print(f, (tm + "/near" + std::to_string(w)).c_str(), g, rn, nullptr, &near, counts);
      } catch (const std::exception& e) {
        std::fprintf(f, "%s %d throw %s\n", tm.c_str(), g, e.what());
      }
    }
  }
}

void PrintFingerprint(int count, bool counts) {
  const char* names[] = {"joystick", "c_shape", "teapot", "cube", "sphere"};
  FILE* f = stdout;
  for (const char* name : names) {
    const TriangleMesh mesh =
        LoadMesh(std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/" + name + ".off");
    Rng rng = StreamRng(99, 100 + mesh.num_faces());
    for (int g = 0; g < count; ++g) {
      const int fingers = 3 + (g % 3);
      const int edges = g % 5 == 0 ? 4 : (g % 5 == 1 ? 6 : 8);
      std::vector<Contact> contacts;
      for (int i = 0; i < fingers; ++i)
        contacts.push_back(ContactAt(mesh, SampleSurfacePoint(mesh, rng)));
      const double mu = 0.2 + 0.8 * Uniform01(rng);
      const Wrenches W = ContactWrenches(contacts, MeshGraspModel(mesh, mu, edges));
      for (int metric = 0; metric < 2; ++metric) {
        if (metric == 1 && (fingers > 4 || edges > 6)) continue;
        QualityOptions o;
        o.metric = metric ? Metric::kLinf : Metric::kL1;
        o.group_size = edges;
        std::array<int, 6> cols;
        const std::string t = std::string(name) + (metric ? "/linf" : "/l1");
        const QualityResult exact = internal::FastQualityWithFacet(W, o, &cols);
        Print(f, (t + "/exact").c_str(), g, exact, &cols, nullptr, counts);
        const double cuts[] = {
            exact.q * 1.001, exact.q * 0.999, exact.q + 1e-3, exact.q - 1e-3, 0.0, 0.02, 0.06};
        for (int c = 0; c < 7; ++c) {
          o.cutoff = cuts[c];
          const QualityResult rc = internal::FastQualityWithFacet(W, o, &cols);
          Print(f, (t + "/cut" + std::to_string(c)).c_str(), g, rc, &cols, nullptr, counts);
        }
        o.cutoff = -INFINITY;
        internal::NearFacets near;
        near.max_count = 8;
        near.width = (g % 2) ? 0.02 : 2.0 * W.colwise().norm().maxCoeff();
        const QualityResult rn = internal::FastQualityWithFacet(W, o, nullptr, &near);
        Print(f, (t + "/near").c_str(), g, rn, nullptr, &near, counts);
        // public path (scaling)
        const QualityResult pub = EvaluateQuality(W * 3.7, o);
        Print(f, (t + "/pub").c_str(), g, pub, nullptr, nullptr, counts);
      }
    }
  }
  // Special sets.
  {
    // thin slabs
    for (std::uint64_t seed = 27400; seed < 27400 + count / 10; ++seed) {
      for (double thick : {3e-9, 1e-8, 1e-6}) {
        Rng rng = StreamRng(seed, 1);
        Wrenches W(6, 24);
        for (int i = 0; i < 24; ++i) {
          for (int k = 0; k < 6; ++k) W(k, i) = 2.0 * Uniform01(rng) - 1.0;
          W(5, i) *= thick;
        }
        PrintAll(f, "slab", int(seed), W, counts, 8);
      }
    }
    // corner cube
    GraspModel model;
    model.mu = 1.0;
    model.cone_edges = 8;
    model.torque_scale = std::sqrt(3.0) * 0.025;
    const double x[4] = {-1, 1, -1, 1}, y[4] = {-1, -1, 1, 1}, z[4] = {1, -1, -1, 1};
    for (std::uint64_t seed = 1; seed <= std::uint64_t(count / 5); ++seed) {
      Rng rng = StreamRng(seed, 7);
      const double inset = seed % 3 == 0 ? 2.5e-9 : (seed % 3 == 1 ? 1e-6 : 1e-3);
      std::vector<Contact> contacts;
      for (int i = 0; i < 4; ++i) {
        const double ix = inset * Uniform01(rng), iy = inset * Uniform01(rng);
        Contact c;
        c.p = Eigen::Vector3d(x[i] * (0.025 - ix), y[i] * (0.025 - iy), z[i] * 0.025);
        c.n_out = Eigen::Vector3d(0, 0, z[i]);
        contacts.push_back(c);
      }
      PrintAll(f, "corner", int(seed), ContactWrenches(contacts, model), counts, 8);
    }
    // structured
    {
      Wrenches W(6, 12);
      W << Eigen::Matrix<double, 6, 6>::Identity(), -Eigen::Matrix<double, 6, 6>::Identity();
      PrintAll(f, "unit12", 0, W, counts, 0);
    }
    {
      Wrenches W(6, 64);
      for (int c = 0; c < 64; ++c)
        for (int k = 0; k < 6; ++k) W(k, c) = (c >> k) & 1 ? 1.0 : -1.0;
      for (double s : {0.0, 1.0, 1.25, 0.75}) {
        Wrenches D = W;
        D.row(0).array() += s;
        PrintAll(f, "cube64", int(s * 100), D, counts, 8);
      }
    }
    // random sphere/cube, degenerate variants
    Rng rng = StreamRng(6, 3);
    for (int trial = 0; trial < count / 2; ++trial) {
      const bool cube = trial % 2 == 0;
      const int nc = 3 + trial % 3, edges = 3 + trial % 6;
      std::vector<Contact> cs;
      for (int i = 0; i < nc; ++i) {
        Contact c;
        if (!cube) {
          Eigen::Vector3d v;
          for (int k = 0; k < 3; ++k) v(k) = StandardNormal(rng);
          c.p = v.normalized();
          c.n_out = c.p;
        } else {
          const int axis = UniformInt(rng, 3);
          const double side = UniformInt(rng, 2) == 0 ? -1.0 : 1.0;
          for (int k = 0; k < 3; ++k) c.p(k) = 2.0 * Uniform01(rng) - 1.0;
          c.p(axis) = side;
          c.n_out = Eigen::Vector3d::Zero();
          c.n_out(axis) = side;
        }
        cs.push_back(c);
      }
      GraspModel m;
      m.mu = 0.2 + 0.8 * Uniform01(rng);
      m.cone_edges = edges;
      const Wrenches W = ContactWrenches(cs, m);
      PrintAll(f, cube ? "rcube" : "rsphere", trial, W, counts, edges);
      if (trial % 4 == 0) {
        Wrenches twice(6, 2 * W.cols());
        twice << W, W;
        PrintAll(f, "twice", trial, twice, counts, 0);
        Wrench u;
        for (int k = 0; k < 6; ++k) u(k) = StandardNormal(rng);
        u.normalize();
        PrintAll(f, "proj", trial, W - u * (u.transpose() * W), counts, 0);
        QualityOptions qo;
        qo.evaluator = Evaluator::kQhull;
        const QualityResult ref = EvaluateQuality(W, qo);
        if (ref.has_facet)
          PrintAll(f, "onfacet", trial, W.colwise() - ref.facet_offset * ref.facet_normal, counts,
                   0);
      }
      // planner-like: one finger moved slightly
      if (trial % 2 == 1) {
        std::vector<Contact> moved = cs;
        Eigen::Vector3d d;
        for (int k = 0; k < 3; ++k) d(k) = 1e-3 * StandardNormal(rng);
        moved[0].p += d - d.dot(moved[0].n_out) * moved[0].n_out;
        PrintAll(f, "moved", trial, ContactWrenches(moved, m), counts, edges);
      }
      // random point sets
      if (trial % 3 == 0) {
        Wrenches P(6, 8 + trial % 40);
        for (int i = 0; i < P.cols(); ++i)
          for (int k = 0; k < 6; ++k) P(k, i) = StandardNormal(rng) + (trial % 2 ? 0.3 : 0.0);
        PrintAll(f, "points", trial, P, counts, 0);
      }
    }
  }
}

}  // namespace
}  // namespace trigrasp

int main(int argc, char** argv) {
  const int count = argc > 1 ? std::atoi(argv[1]) : 2000;
  const bool counts = argc > 2 && std::atoi(argv[2]) != 0;
  trigrasp::PrintFingerprint(count, counts);
  return 0;
}
