#pragma once

// The steps of the polish's model (internal/polish_ascent.cpp): Q near a grasp is modelled as the
// least of affine functions of the contacts' moves in their faces' planes; the linear step
// maximises that least value in a trust region (a linear program, GLPK), and near the optimum a
// step with curvature on the linear step's active set goes first, with a damped BFGS estimate of
// the curvature. Internal: the caller passes consistent sizes (n contacts, k functions).

#include <Eigen/Core>
#include <vector>

#include "trigrasp/mesh/surface_point.h"
#include "trigrasp/mesh/triangle_mesh.h"

namespace trigrasp::internal {

// The model of Q near a grasp x: the least of its affine functions offsets[f] + gradients[f] . d
// (d: the contacts' moves, 3n), in Q's excess over Q(x).
struct PolishModel {
  std::vector<Eigen::VectorXd> gradients;
  std::vector<double> offsets;
  // Each one's facet, by its points (with PolishOptions::bfgs_switch_threshold > 0).
  std::vector<std::vector<std::vector<int>>> points;
};

// A step's coordinates at x: per contact two orthonormal directions of its face's plane (T, 3n
// by 2n), the barycentric change per coordinate (M, 2n by 2n), the rows that keep the contacts in
// their faces (A a <= b), and the model in these coordinates (its least function is c + G' a; G
// 2n by k).
struct StepFrame {
  Eigen::MatrixXd T, M, A, G;
  Eigen::VectorXd b, c;
};

// Minus the Hessian of the Lagrangian (the model's functions weighted by the multipliers of the
// steps taken) in the frame's coordinates (2n by 2n), a damped BFGS estimate; valid as long as
// every contact stays in its face.
struct StepCurvature {
  bool valid = false;
  Eigen::MatrixXd B;
};

// A step: its direction d (3n), for a step within the faces the change of each contact's
// coordinates (alpha, 2n), the gain the model promises, its largest coordinate and whether it
// reached the trust region's bound.
struct PolishStep {
  Eigen::VectorXd d;
  Eigen::VectorXd alpha;
  double predicted = 0.0;
  double largest = 0.0;
  bool on_boundary = false;
  Eigen::VectorXd a;       // in the frame's coordinates
  Eigen::VectorXd lambda;  // the multipliers of the model's functions (sum 1)
};

// The model's best step within the trust region from the contacts (on `mesh`, each with its
// face's normal): every contact moves in its face's plane by at most `radius` along each of two
// orthonormal directions of it (a contact kept_in its face also stays in it), and the least of
// the model's functions is maximised: a linear program (SolveMaxMinStep, GLPK). With frame, the
// step's coordinates go there.
PolishStep SolveLinearStep(const TriangleMesh& mesh, const std::vector<SurfacePoint>& contacts,
                           const std::vector<Eigen::Vector3d>& normals, const PolishModel& model,
                           double radius, const std::vector<bool>& kept_in,
                           StepFrame* frame = nullptr);

// The step with curvature B on the active set of the linear step lp (within the faces, in frame
// fr): the model's functions that lp leaves least, and the rows of the faces it leaves tight, are
// held as equalities, and t - a' B a / 2 is maximised subject to t = c(f) + G(f) . a for each of
// those functions: a linear system (the optimality conditions of that quadratic program). Its
// multipliers must be those of a maximum (>= 0); the step is then cut back into the trust region
// and the faces. Not a step (predicted 0) otherwise.
PolishStep SolveCurvedStep(const StepFrame& fr, const PolishStep& lp, const Eigen::MatrixXd& B,
                           double radius);

// Powell's damped BFGS update of the curvature after a step s (in the frame's coordinates) along
// which the Lagrangian's gradient changed by -change. The first update makes the estimate: the
// identity scaled to the curvature along s. Left as it was when s or the update is degenerate.
void UpdateCurvature(const Eigen::VectorXd& s, const Eigen::VectorXd& change,
                     StepCurvature* curvature);

}  // namespace trigrasp::internal
