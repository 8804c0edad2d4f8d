#pragma once

#include "trigrasp/mesh/surface_point.h"
#include "trigrasp/random.h"

namespace trigrasp {

// A uniform random point of face f.
SurfacePoint SamplePointInFace(const TriangleMesh& mesh, int face, Rng& rng);

// The face an area-weighted draw u in [0, 1) selects: the first face f with area_cdf()(f) > u.
// O(1) on average through the mesh's guide table.
int FaceOfDraw(const TriangleMesh& mesh, double u);

// A uniform random point of the whole surface: a face drawn with probability proportional to its
// area, then a uniform point in it.
SurfacePoint SampleSurfacePoint(const TriangleMesh& mesh, Rng& rng);

}  // namespace trigrasp
