#include "cloud/true_contacts.h"

#include "trigrasp/mesh/closest_point.h"

namespace trigrasp::cloud {

std::vector<Contact> TrueContacts(const TriangleMesh& mesh, const std::vector<Contact>& contacts) {
  std::vector<Contact> out;
  out.reserve(contacts.size());
  for (const Contact& c : contacts) out.push_back(ContactAt(mesh, ClosestPoint(mesh, c.p)));
  return out;
}

}  // namespace trigrasp::cloud
