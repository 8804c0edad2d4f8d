// Which side of a surface is out: closed meshes by their volume, open ones by the rule of
// OrientOpenComponents (repair_soup.cpp), and the same mesh, and the same plan, whichever way the
// file winds its faces.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "test_meshes.h"
#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/mesh/triangle_mesh.h"
#include "trigrasp/planner/grasp_surface.h"
#include "trigrasp/planner/planner.h"

namespace trigrasp {
namespace {

struct Arrays {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
};

// The faces of `mesh` for which keep(centroid) holds, over the same vertices.
template <typename Keep>
Arrays Part(const TriangleMesh& mesh, Keep keep) {
  std::vector<int> kept;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) c += mesh.vertices().row(mesh.faces()(f, k)).transpose() / 3.0;
    if (keep(c)) kept.push_back(f);
  }
  Arrays a{mesh.vertices(), Eigen::MatrixX3i(kept.size(), 3)};
  for (std::size_t i = 0; i < kept.size(); ++i) a.F.row(i) = mesh.faces().row(kept[i]);
  return a;
}

// Every face reversed, as a file written the other way round has it: (a, b, c) to (c, b, a).
Eigen::MatrixX3i Reversed(Eigen::MatrixX3i F) {
  F.col(0).swap(F.col(2));
  return F;
}

Arrays Shifted(Arrays a, const Eigen::Vector3d& by) {
  a.V.rowwise() += by.transpose();
  return a;
}

Arrays Joined(const Arrays& a, const Arrays& b) {
  Arrays j{Eigen::MatrixX3d(a.V.rows() + b.V.rows(), 3),
           Eigen::MatrixX3i(a.F.rows() + b.F.rows(), 3)};
  j.V << a.V, b.V;
  j.F << a.F, (b.F.array() + static_cast<int>(a.V.rows())).matrix();
  return j;
}

// The fraction of faces whose normal points away from `centre`.
double OutwardShare(const TriangleMesh& mesh, const Eigen::Vector3d& centre) {
  int out = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) c += mesh.vertices().row(mesh.faces()(f, k)).transpose() / 3.0;
    out += mesh.face_normals().row(f).dot(c - centre) > 0.0;
  }
  return static_cast<double>(out) / mesh.num_faces();
}

const TriangleMesh& Sphere() {
  static const TriangleMesh sphere = testing_meshes::UvSphere(24, 12);
  return sphere;
}

// A scan open at the neck (a sphere without its bottom cap), a bowl (the upper hemisphere) and an
// open tube (the band around the equator) face away from their centre, whichever way the file
// winds them; before, an open mesh kept the file's winding and an inward scan planned with
// normals pointing into the object.
TEST(Orientation, OpenSurfacesFaceOutwardWhicheverWayTheFileWindsThem) {
  const Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  const std::vector<Arrays> open = {
      Part(Sphere(), [](const Eigen::Vector3d& c) { return c.z() > -0.8; }),
      Part(Sphere(), [](const Eigen::Vector3d& c) { return c.z() > 0.0; }),
      Part(Sphere(), [](const Eigen::Vector3d& c) { return std::abs(c.z()) < 0.5; })};
  for (std::size_t i = 0; i < open.size(); ++i) {
    const TriangleMesh as_is(open[i].V, open[i].F);
    const TriangleMesh reversed(open[i].V, Reversed(open[i].F));
    EXPECT_FALSE(as_is.closed());
    EXPECT_EQ(OutwardShare(as_is, centre), 1.0) << i;
    EXPECT_EQ(OutwardShare(reversed, centre), 1.0) << i;
    EXPECT_FALSE(as_is.diagnostics().reoriented) << i;
    EXPECT_TRUE(reversed.diagnostics().reoriented) << i;
    EXPECT_EQ(reversed.faces(), as_is.faces()) << i;
    EXPECT_EQ(as_is.diagnostics().orientation_ambiguous, 0);
  }
}

// A sheet encloses nothing: it faces along its summed area vector's largest axis, and says it
// was a tie-break. Each component of a mesh is oriented on its own.
TEST(Orientation, SheetsAreAmbiguousAndComponentsAreOrientedEachOnItsOwn) {
  Arrays sheet{Eigen::MatrixX3d(4, 3), Eigen::MatrixX3i(2, 3)};
  sheet.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  sheet.F << 0, 2, 1, 0, 3, 2;  // facing -z
  const TriangleMesh flat(sheet.V, sheet.F);
  EXPECT_EQ(flat.diagnostics().orientation_ambiguous, 1);
  for (int f = 0; f < flat.num_faces(); ++f)
    EXPECT_EQ(flat.face_normals().row(f), Eigen::RowVector3d(0, 0, 1));
  EXPECT_EQ(TriangleMesh(sheet.V, Reversed(sheet.F)).faces(), flat.faces());

  // An inward bowl beside an outward one, and a sheet: each decided alone.
  const Arrays bowl = Part(Sphere(), [](const Eigen::Vector3d& c) { return c.z() > 0.0; });
  Arrays inward = Shifted(bowl, Eigen::Vector3d(5, 0, 0));
  inward.F = Reversed(inward.F);
  const Arrays all = Joined(Joined(bowl, inward), Shifted(sheet, Eigen::Vector3d(0, 5, 0)));
  const TriangleMesh mesh(all.V, all.F);
  EXPECT_EQ(mesh.diagnostics().components, 3);
  EXPECT_EQ(mesh.diagnostics().orientation_ambiguous, 1);
  EXPECT_TRUE(mesh.diagnostics().reoriented);
  for (int f = 0; f < bowl.F.rows(); ++f) {
    const Eigen::Vector3d c0 = Eigen::Vector3d::Zero(), c1(5, 0, 0);
    Eigen::Vector3d c = Eigen::Vector3d::Zero(), c_shift = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      c += mesh.vertices().row(mesh.faces()(f, k)).transpose() / 3.0;
      c_shift += mesh.vertices().row(mesh.faces()(bowl.F.rows() + f, k)).transpose() / 3.0;
    }
    EXPECT_GT(mesh.face_normals().row(f).dot(c - c0), 0.0);
    EXPECT_GT(mesh.face_normals().row(bowl.F.rows() + f).dot(c_shift - c1), 0.0);
  }
}

// Reversing every face of any mesh, open or closed, one component or several, changes neither
// the mesh nor the plan on it.
TEST(Orientation, ReversingEveryFaceChangesNeitherTheMeshNorThePlan) {
  const TriangleMesh cube = testing_meshes::Cube();
  const std::vector<Arrays> meshes = {
      {cube.vertices(), cube.faces()},
      {Sphere().vertices(), Sphere().faces()},
      Part(Sphere(), [](const Eigen::Vector3d& c) { return c.z() > -0.8; }),
      Part(Sphere(), [](const Eigen::Vector3d& c) { return std::abs(c.z()) < 0.5; }),
      Joined(Part(Sphere(), [](const Eigen::Vector3d& c) { return c.z() > 0.0; }),
             Shifted({cube.vertices(), cube.faces()}, Eigen::Vector3d(4, 0, 0)))};
  PlannerOptions options;
  options.K = 30;
  options.restarts = 3;
  options.seed = 11;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const TriangleMesh a(meshes[i].V, meshes[i].F);
    const TriangleMesh b(meshes[i].V, Reversed(meshes[i].F));
    ASSERT_EQ(a.faces(), b.faces()) << i;
    const MeshSurface sa(a), sb(b);
    const PlanResult pa = PlanGrasp(sa, MeshGraspModel(a, 0.5, 8), options);
    const PlanResult pb = PlanGrasp(sb, MeshGraspModel(b, 0.5, 8), options);
    EXPECT_EQ(pa.q, pb.q) << i;
    EXPECT_EQ(pa.evaluations, pb.evaluations) << i;
    ASSERT_EQ(pa.contacts.size(), pb.contacts.size());
    for (std::size_t k = 0; k < pa.contacts.size(); ++k) {
      EXPECT_EQ(ContactAt(a, pa.contacts[k]).p, ContactAt(b, pb.contacts[k]).p) << i;
      EXPECT_EQ(ContactAt(a, pa.contacts[k]).n_out, ContactAt(b, pb.contacts[k]).n_out) << i;
    }
  }
}

}  // namespace
}  // namespace trigrasp
