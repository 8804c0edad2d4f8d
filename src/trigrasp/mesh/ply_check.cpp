// The mesh module's side of trigrasp/internal/ply_check.h.
#include "trigrasp/internal/ply_check.h"

#include "trigrasp/check.h"
#include "trigrasp/mesh/internal/line_checks.h"

namespace trigrasp::internal {

std::string PlyProblem(const std::string& bytes) {
  try {
    PrecheckPly(bytes);
  } catch (const ReadError& e) {
    const std::string reason = e.what();
    TRIGRASP_CHECK(!reason.empty(), "a PLY check failed without a reason");
    return reason;
  }
  return "";
}

}  // namespace trigrasp::internal
