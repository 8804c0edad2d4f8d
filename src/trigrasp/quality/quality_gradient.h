#pragma once

// The derivative of Q with respect to the wrenches and the contact positions, at an evaluated
// grasp. Q is the smallest support value min_{|u| = 1} h(u) of the hull (docs/design.md,
// "Definitions"), in force closure and outside it alike, so where its minimiser u (the nearest
// facet's normal, or the separating direction) is unique, Danskin's theorem gives
//   dQ = sum_k lambda_k u . dw_k,
// with lambda the convex weights that write the nearest point Q u as a combination of the
// wrenches on that facet (kL1: one combination of all wrenches; kLinf: one per contact, since a
// facet of the Minkowski sum is a sum of one face per cone). Where several facets are nearly as
// near, this is the gradient of one of them: a subgradient, what a bundle or trust-region method
// needs.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/quality/quality.h"

namespace trigrasp {

struct QualityGradient {
  bool valid = false;
  std::string why;          // when not valid: e.g. "the result has no facet"
  Wrenches dq_dw;           // 6 by N: dQ = sum_k dq_dw.col(k) . dw_k
  std::vector<int> active;  // the wrenches with a non-zero weight
  // The facet's points with a non-zero weight, each as the columns of W it sums (one column
  // under kL1, one per contact under kLinf): what identifies the facet as the wrenches move.
  std::vector<std::vector<int>> facet_points;
};

// At result = EvaluateQuality(W, options). Not valid (and why says so) when the result has no
// facet (a lower-dimensional hull, a below_cutoff result) or the facet's weights cannot be
// found. Throws InputError for what EvaluateQuality would refuse.
QualityGradient QualityGradientOf(const Wrenches& W, const QualityResult& result,
                                  const QualityOptions& options = {});

// The points of the hull on its supporting hyperplane with unit normal `normal` (those that
// attain the support value h(normal)): the wrenches (kL1) or the Minkowski points, sums of one
// wrench per contact (kLinf), each as the columns of W it sums, as QualityGradient::facet_points.
// Empty when there are more than 4096. A facet near the nearest one is given by these points:
// PolishGrasp follows it as the wrenches move. Throws InputError for what EvaluateQuality would
// refuse.
std::vector<std::vector<int>> SupportingPoints(const Wrenches& W, const Wrench& normal,
                                               const QualityOptions& options = {});

// dQ / dp_i of each of the n contacts whose per_contact wrenches (GraspModel::
// wrenches_per_contact()) are consecutive columns of W: the position enters only the torques
// (p - c) x f / rho, so dQ/dp = sum_k f_k x g_k / rho, with g_k the torque rows of dq_dw's column
// k (a soft contact's torsional wrenches, with f = 0, add nothing: they depend on the face's
// normal alone).
std::vector<Eigen::Vector3d> ContactPositionGradient(const Wrenches& W, const Wrenches& dq_dw,
                                                     int per_contact, double torque_scale);

}  // namespace trigrasp
