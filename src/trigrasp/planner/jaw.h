#pragma once

// The parallel-jaw gripper: two soft contacts on the line the jaw closes along, an opening range,
// and two box fingers that must have room around the object.
//
// The model. The jaw closes along the axis x through its two contacts a and b (x from a to b), so
// each finger presses along the axis; the contacts are where the closing line first meets the
// surface from either side (the segments from the open fingers to the contacts are clear of the
// mesh). Each finger is a box, `finger_thickness` along x (outward from the opening),
// `finger_width` along y and `finger_depth` along the approach direction z, its inner face at the
// open jaw's half width max_width / 2 from the midpoint, the contact at the middle of its depth;
// behind the fingers the palm, a box (JawOptions::palm_*). The gripper reaches its pose along +z
// from outside the object: each box extends back along -z past the object's bounding box (its
// path in), and none may meet the mesh (CGAL's AABB tree on the triangles; a whole part of the
// mesh inside a box counts too).
// Of `approaches` directions evenly spaced about the axis, the one nearest to the direction from
// the midpoint towards the object's centre of mass (from outside inwards) that has room is taken.

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/mesh/surface_point.h"
#include "trigrasp/mesh/triangle_mesh.h"
#include "trigrasp/planner/planner.h"

namespace trigrasp {

struct JawOptions {
  // The opening range: the contacts' distance must lie in [min_width, max_width] (mesh units;
  // metres for a mesh in metres). max_width > 0 is required.
  double max_width = 0.0;
  double min_width = 0.0;
  // The fingers' boxes (mesh units), each > 0. The defaults are a common research gripper's.
  double finger_depth = 0.04;
  double finger_width = 0.02;
  double finger_thickness = 0.01;
  // The palm: a box behind the fingers, from z = -finger_depth / 2 back by palm_depth, palm_length
  // along x (the closing axis; at least the open fingers' outer span, max_width + 2
  // finger_thickness, whatever is given) and palm_width along y, centred on the axis. Each >= 0;
  // palm_width = 0 is no palm. The defaults are about the Franka Hand's (0.2 x 0.06 x 0.06 m).
  double palm_length = 0.2;
  double palm_width = 0.06;
  double palm_depth = 0.06;
  int approaches = 8;  // approach directions tried about the axis, at least 1
  // A gripper mesh instead of the finger and palm boxes (the fingers' contacts and their line of
  // action stay the model's above): a closed triangle mesh, gripper_vertices (rows x, y, z) and
  // gripper_faces (rows of three vertex indices), in its own frame, and gripper_transform, the
  // 4x4 affine map from that frame to the grasp frame (JawPose::pose's: origin midway between
  // the contacts, x the closing axis, z the approach; mesh units). No faces: the boxes. Like
  // the boxes it has its path in: the mesh swept back along -z past the object's bounding box.
  Eigen::MatrixX3d gripper_vertices;
  Eigen::MatrixX3i gripper_faces;
  Eigen::Matrix4d gripper_transform = Eigen::Matrix4d::Identity();

  // False, and says why in *error (naming the field), when an option is out of range.
  bool IsValid(std::string* error) const;
};

// Where the gripper is for a contact pair.
struct JawPose {
  double width = 0.0;                                   // |b - a|, the jaw's opening at the grasp
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();      // x: from contact a to contact b
  Eigen::Vector3d approach = Eigen::Vector3d::UnitZ();  // z: the direction the gripper moves in
  // The gripper frame: origin midway between the contacts, columns x, y = z cross x, z; in the
  // mesh's units (metres for a mesh in metres).
  Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();
  int approach_index = 0;  // which of JawOptions::approaches (0: the preferred direction)
};

// The mesh as the jaw meets it: an AABB tree of its triangles (CGAL, built once), for the line
// of action and the fingers' room. Immutable after construction; any threads may use it at once.
class JawScene {
 public:
  // Throws InputError when the options are invalid (JawOptions::IsValid).
  JawScene(const TriangleMesh& mesh, const JawOptions& options);
  ~JawScene();
  JawScene(const JawScene&) = delete;
  JawScene& operator=(const JawScene&) = delete;

  // The pose of the jaw closing on the points a and b of the surface when the grasp is one the
  // model admits (opening in range, line of action clear, some approach with room); otherwise
  // none.
  std::optional<JawPose> Pose(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;

  // The pose of the jaw closing on a and b (a != b) with its approach turned by `angle` radians
  // about the axis from the preferred direction (towards the centre of mass), whatever the
  // opening, the line of action and the fingers' room; approach_index is 0.
  JawPose PoseAt(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double angle) const;

  // Whether each finger, open at max_width / 2 from the midpoint of a and b, closes onto its
  // contact through nothing but air.
  bool LineClear(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;

  // Where the line through p with direction d meets the surface first and last (the contacts of
  // a jaw closing along it), or none when it meets the surface in fewer than two points.
  std::optional<std::pair<SurfacePoint, SurfacePoint>> LineContacts(const Eigen::Vector3d& p,
                                                                    const Eigen::Vector3d& d) const;

  // The contacts of the jaw, open at max_width and centred at `mid`, closing along the direction
  // x: where the segment mid -+ (max_width / 2) x meets the surface nearest to either end, or
  // none when it meets the surface in fewer than two points.
  std::optional<std::pair<SurfacePoint, SurfacePoint>> ClosingContacts(
      const Eigen::Vector3d& mid, const Eigen::Vector3d& x) const;

  // Whether the gripper at this pose, its boxes (fingers and palm) or its mesh
  // (JawOptions::gripper_faces), with the path in, meets the mesh: a face of the mesh meets the
  // gripper's surface or that of its path, or a connected part of the mesh lies inside the
  // gripper or its path.
  bool FingersCollide(const JawPose& pose) const;

  const JawOptions& options() const { return options_; }

  // The gripper's boxes in its frame (fingers, then the palm when there is one), each as its
  // lowest and highest corner, with the path in back along -z to z = -(finger_depth / 2 +
  // reach); reach is the mesh's bounding-box diagonal.
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> GripperBoxes() const;

 private:
  struct Tree;
  struct Gripper;
  bool MeshGripperCollides(const JawPose& pose) const;

  const TriangleMesh& mesh_;
  JawOptions options_;
  double size_ = 0.0;  // the bounding box's diagonal
  std::unique_ptr<Tree> tree_;
  std::unique_ptr<Gripper> gripper_;  // with a gripper mesh
};

// The gripper's boxes in its frame (fingers, the one at -x first, then the palm when
// palm_width > 0), each as its lowest and highest corner: the fingers open, their inner faces at
// x = -+max_width / 2, z from -finger_depth / 2 to finger_depth / 2; the palm from z =
// -finger_depth / 2 back by palm_depth, max(palm_length / 2, max_width / 2 + finger_thickness)
// either side of the axis. Each box reaches `reach` further back along -z (its path in; 0 for
// the boxes themselves, as `trigrasp simulate` builds them).
std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> JawBoxes(const JawOptions& options,
                                                                  double reach);

struct JawPlanResult {
  // The walker's result on two soft contacts (PlanGrasp's fields). No contacts, with termination
  // PlanTermination::kNoAdmissibleGrasp, when no random antipodal draw gave a pair the jaw admits.
  PlanResult plan;
  std::optional<JawPose> pose;  // the gripper's pose for plan.contacts, when there are contacts

  // PlanResult::BriefReport, with the width when there is a grasp.
  std::string BriefReport() const;
};

// Plans a parallel-jaw grasp: Algorithm 1 on two contacts under the jaw's rules. The K phase and
// every start search draw antipodal pairs (a uniform point of the surface, a closing direction
// uniform in its friction cone about the inward normal, the contacts where that line meets the
// surface first and last; redrawn until their distance is within the opening range, at most
// kJawDrawAttempts times per draw). The fingers' room, the costly check, is asked only of the
// pairs kept: the best K-phase pair it admits sets Thr, a start must pass Thr and have room, and
// a move of the walk, Algorithm 2's one contact at a time, is the best candidate with room; with
// options.polish each restart's walk is then polished with every step admitted by the jaw
// (PolishGrasp: the contacts move together, which the walk's one-at-a-time moves do poorly on a
// pair; `trigrasp plan-jaw` sets polish_options.bfgs_switch_threshold to 0, linear steps only: a
// pair's evaluations are cheap and its admission checks dear). options.fingers is taken as 2. The
// model's contact type is used as given: a jaw's contacts are soft (GraspModel::contact), and with
// hard ones no pair is in force closure.
// @throws InputError for invalid model, jaw or planner options.
JawPlanResult PlanJawGrasp(const TriangleMesh& mesh, const GraspModel& model, const JawOptions& jaw,
                           const PlannerOptions& options);

inline constexpr int kJawDrawAttempts = 100;

}  // namespace trigrasp
