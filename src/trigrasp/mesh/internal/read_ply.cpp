// The reference reader of PLY: the header, then a walk over every element and property the header
// declares, in every encoding, taking x, y, z of the vertices and the face list and skipping the
// rest. CGAL's PLY reader reads only some of these files (it refuses short and unsigned short
// indices, integer coordinates, and a face list beside a list of texture coordinates in ASCII).
#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "trigrasp/mesh/internal/line_checks.h"

namespace trigrasp::internal {
namespace {

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

struct PlyTypeName {
  const char* name;
  PlyType type;
};
constexpr PlyTypeName kTypes[] = {
    {"char", PlyType::kInt8},      {"int8", PlyType::kInt8},       {"uchar", PlyType::kUint8},
    {"uint8", PlyType::kUint8},    {"short", PlyType::kInt16},     {"int16", PlyType::kInt16},
    {"ushort", PlyType::kUint16},  {"uint16", PlyType::kUint16},   {"int", PlyType::kInt32},
    {"int32", PlyType::kInt32},    {"uint", PlyType::kUint32},     {"uint32", PlyType::kUint32},
    {"float", PlyType::kFloat32},  {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
    {"float64", PlyType::kFloat64}};

PlyType TypeNamed(const std::string& name) {
  for (const PlyTypeName& t : kTypes)
    if (name == t.name) return t.type;
  throw ReadError("cannot parse PLY: unknown property type " + Quote(name));
}

std::size_t SizeOf(PlyType type) {
  switch (type) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 8;
}

bool IsReal(PlyType type) { return type == PlyType::kFloat32 || type == PlyType::kFloat64; }

// What the mesh takes from a property.
enum class Role { kSkip, kX, kY, kZ, kIndices };

struct PlyProperty {
  std::string name;
  std::string type_name;  // a scalar's type, a list's value type
  bool list = false;
  PlyType count_type = PlyType::kUint8;  // a list's
  std::string count_type_name;
  PlyType type = PlyType::kFloat32;  // a scalar's, a list's values'
  Role role = Role::kSkip;
};

struct PlyElement {
  std::string name;
  unsigned long long count = 0;
  std::vector<PlyProperty> properties;
};

// A value of a binary file, as double (integers of up to 32 bits are exact).
double LoadBinary(const char* p, PlyType type, bool big_endian) {
  unsigned char b[8];
  const std::size_t n = SizeOf(type);
  for (std::size_t i = 0; i < n; ++i)
    b[i] = static_cast<unsigned char>(p[big_endian ? n - 1 - i : i]);  // little-endian host
  switch (type) {
    case PlyType::kInt8: {
      std::int8_t x;
      std::memcpy(&x, b, 1);
      return x;
    }
    case PlyType::kUint8:
      return b[0];
    case PlyType::kInt16: {
      std::int16_t x;
      std::memcpy(&x, b, 2);
      return x;
    }
    case PlyType::kUint16: {
      std::uint16_t x;
      std::memcpy(&x, b, 2);
      return x;
    }
    case PlyType::kInt32: {
      std::int32_t x;
      std::memcpy(&x, b, 4);
      return x;
    }
    case PlyType::kUint32: {
      std::uint32_t x;
      std::memcpy(&x, b, 4);
      return x;
    }
    case PlyType::kFloat32: {
      float x;
      std::memcpy(&x, b, 4);
      return x;
    }
    case PlyType::kFloat64: {
      double x;
      std::memcpy(&x, b, 8);
      return x;
    }
  }
  return 0.0;
}

// An ASCII value of the property's type: a float is read as a float (then widened), as the
// one-pass reader does. False when the token is not a number of that type.
bool ParseAscii(std::string_view token, PlyType type, double* x) {
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  if (type == PlyType::kFloat32) {
    float f = 0.0f;
    const auto [ptr, ec] = std::from_chars(token.data(), end, f);
    if (ec == std::errc() && ptr == end) {
      *x = f;
      return true;
    }
    // What from_chars does not take (a leading '+', a value beyond float's range): strtof.
    const std::string copy(token);
    char* stop = nullptr;
    f = std::strtof(copy.c_str(), &stop);
    *x = f;
    return *stop == '\0';
  }
  if (type == PlyType::kFloat64) {
    const auto [ptr, ec] = std::from_chars(token.data(), end, *x);
    if (ec == std::errc() && ptr == end) return true;
    const std::string copy(token);
    char* stop = nullptr;
    *x = std::strtod(copy.c_str(), &stop);
    return *stop == '\0';
  }
  long long i = 0;
  const std::string copy(token);
  if (!ParseInt(copy, &i)) return false;
  *x = static_cast<double>(i);
  return true;
}

// The tokens of an ASCII body: one item per line when the body has as many non-empty lines as
// the header has items (what writers write; a line's values past those its properties take are
// left), else one stream of values.
class AsciiBody {
 public:
  AsciiBody(const std::string& text, std::size_t begin, bool per_line)
      : text_(text), p_(begin), per_line_(per_line) {
    while (p_ < text_.size() && IsSpace(text_[p_])) ++p_;
  }

  // The next value of the current item; empty at the end of its line (per line) or of the file.
  std::string_view Next() {
    while (p_ < text_.size() && IsSpace(text_[p_]) && !(per_line_ && text_[p_] == '\n')) ++p_;
    const std::size_t begin = p_;
    while (p_ < text_.size() && !IsSpace(text_[p_])) ++p_;
    return std::string_view(text_).substr(begin, p_ - begin);
  }
  // Per line: on to the next non-empty line (the rest of this one is left).
  void EndItem() {
    if (!per_line_) return;
    while (p_ < text_.size() && text_[p_] != '\n') ++p_;
    while (p_ < text_.size() && IsSpace(text_[p_])) ++p_;
  }
  std::size_t left() const { return text_.size() - p_; }

 private:
  static bool IsSpace(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }
  const std::string& text_;
  std::size_t p_;
  bool per_line_;
};

}  // namespace

RawSoup ReadPly(const std::string& text) {
  if (text.compare(0, 3, "ply") != 0) throw ReadError("cannot parse PLY: no 'ply' magic word");
  // The header ends at the line "end_header" (a comment may hold the words).
  std::size_t header_end = text.find("end_header");
  while (header_end != std::string::npos &&
         !((header_end > 0 && text[header_end - 1] == '\n') &&
           (header_end + 10 == text.size() || text[header_end + 10] == '\n' ||
            text[header_end + 10] == '\r' || text[header_end + 10] == ' ')))
    header_end = text.find("end_header", header_end + 1);
  if (header_end == std::string::npos) throw ReadError("cannot parse PLY: no end_header");
  const auto body_start = text.find('\n', header_end);
  const std::size_t body = body_start == std::string::npos ? text.size() : body_start + 1;
  std::istringstream header(text.substr(0, header_end));
  std::string line, format;
  unsigned long long min_bytes = 0, min_lines = 0, current_count = 0;
  bool in_element = false;
  std::vector<PlyElement> elements;
  int number = 0;
  while (std::getline(header, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string at = "cannot parse PLY: line " + std::to_string(number) + ": ";
    std::istringstream in(line);
    std::string word;
    in >> word;
    if (number == 1) {
      if (word != "ply" || (in >> word)) throw ReadError(at + "expected 'ply'");
    } else if (word == "format") {
      in >> format;
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
        throw ReadError(at + "unknown format " + Quote(format));
    } else if (word == "comment" || word == "obj_info" || word.empty()) {
      continue;
    } else if (word == "element") {
      std::string name, count_text;
      in >> name >> count_text;
      long long count = 0;
      if (name.empty() || !ParseInt(count_text, &count) || count < 0)
        throw ReadError(at + "element " + Quote(name) + " has count " + Quote(count_text));
      current_count = static_cast<unsigned long long>(count);
      in_element = true;
      elements.push_back({name, current_count, {}});
      min_lines = std::min<unsigned long long>(min_lines + current_count, 1ull << 62);
    } else if (word == "property") {
      if (!in_element) throw ReadError(at + "a property before any element");
      PlyProperty property;
      in >> property.type_name;
      if (property.type_name == "list") {
        in >> property.count_type_name >> property.type_name;
        property.list = true;
        property.count_type = TypeNamed(property.count_type_name);
      }
      property.type = TypeNamed(property.type_name);
      in >> property.name;
      if (property.list && IsReal(property.count_type))
        throw ReadError("cannot parse PLY: element " + Quote(elements.back().name) +
                        ": a list count of type " + Quote(property.count_type_name));
      if (property.name.empty()) throw ReadError(at + "a property without a name");
      // A list has at least its count.
      const unsigned long long size = SizeOf(property.list ? property.count_type : property.type);
      elements.back().properties.push_back(property);
      min_bytes = std::min<unsigned long long>(min_bytes + current_count * size, 1ull << 62);
    } else {
      throw ReadError(at + "unexpected " + Quote(word) + " in the header");
    }
  }
  if (format.empty()) throw ReadError("cannot parse PLY: no format line");
  const bool ascii = format == "ascii", big_endian = format == "binary_big_endian";
  unsigned long long lines = 0, nonempty = 0;
  if (ascii) {
    bool blank = true;
    for (std::size_t i = body; i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++lines;
        nonempty += !blank;
        blank = true;
      } else if (!std::isspace(static_cast<unsigned char>(text[i]))) {
        blank = false;
      }
    }
    if (!text.empty() && text.back() != '\n') {
      ++lines;
      nonempty += !blank;
    }
    if (lines < min_lines)
      throw ReadError("cannot parse PLY: truncated: the header promises " +
                      std::to_string(min_lines) + " lines of elements, the file has " +
                      std::to_string(lines));
  } else if (text.size() - body < min_bytes) {
    throw ReadError("cannot parse PLY: truncated: the header promises at least " +
                    std::to_string(min_bytes) + " bytes of elements, the file has " +
                    std::to_string(text.size() - body));
  }

  // The roles: x, y, z of the first vertex element, the first face list of vertex indices.
  PlyElement* vertex = nullptr;
  PlyElement* face = nullptr;
  for (PlyElement& e : elements) {
    if (e.name == "vertex" && vertex == nullptr) vertex = &e;
    if (e.name == "face" && face == nullptr) face = &e;
  }
  if (vertex != nullptr) {
    for (PlyProperty& p : vertex->properties) {
      const Role axis = p.name == "x"   ? Role::kX
                        : p.name == "y" ? Role::kY
                        : p.name == "z" ? Role::kZ
                                        : Role::kSkip;
      if (axis == Role::kSkip) continue;
      if (p.list) throw ReadError("cannot parse PLY: vertex property " + p.name + " is a list");
      const bool taken = std::any_of(vertex->properties.begin(), vertex->properties.end(),
                                     [&](const PlyProperty& q) { return q.role == axis; });
      if (!taken) p.role = axis;
    }
  }
  if (face != nullptr) {
    for (PlyProperty& p : face->properties)
      if (p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) {
        if (IsReal(p.type))
          throw ReadError("cannot parse PLY: the face list " + p.name + " has values of type " +
                          Quote(p.type_name) + "; vertex indices are integers");
        p.role = Role::kIndices;
        break;
      }
  }

  RawSoup soup;
  const unsigned long long items_in_file = min_lines;
  AsciiBody tokens(text, body, ascii && nonempty == items_in_file);
  std::size_t p = body;
  auto too_many = [&](const PlyElement& e, unsigned long long item, long double count) {
    throw ReadError("cannot parse PLY: element " + Quote(e.name) + " item " + std::to_string(item) +
                    " has a list of " + std::to_string(static_cast<long long>(count)) +
                    " values, more than the file holds");
  };
  auto truncated = [&](const PlyElement& e, unsigned long long item) {
    throw ReadError("cannot parse PLY: truncated: element " + Quote(e.name) + " item " +
                    std::to_string(item) + " is cut short");
  };
  auto not_a_number = [&](const PlyElement& e, unsigned long long item, const PlyProperty& prop,
                          std::string_view token) {
    throw ReadError("cannot parse PLY: element " + Quote(e.name) + " item " + std::to_string(item) +
                    ": expected a " + prop.type_name + " for " + prop.name + ", got " +
                    Quote(std::string(token)));
  };
  for (const PlyElement& e : elements) {
    if (e.count > 0 && e.properties.empty())
      throw ReadError("cannot parse PLY: element " + Quote(e.name) + " has " +
                      std::to_string(e.count) + " items and no properties");
    const bool is_vertex = &e == vertex;
    if (is_vertex) soup.points.reserve(static_cast<std::size_t>(e.count));
    for (unsigned long long item = 0; item < e.count; ++item) {
      std::array<double, 3> point{0.0, 0.0, 0.0};
      for (const PlyProperty& property : e.properties) {
        const bool taken = property.role != Role::kSkip;
        if (ascii) {
          const std::string_view first = tokens.Next();
          if (first.empty()) truncated(e, item);
          if (!property.list) {
            if (!taken) continue;
            double x = 0.0;
            if (!ParseAscii(first, property.type, &x)) not_a_number(e, item, property, first);
            point[static_cast<int>(property.role) - static_cast<int>(Role::kX)] = x;
            continue;
          }
          long long count = 0;
          if (!ParseInt(std::string(first), &count))
            throw ReadError("cannot parse PLY: element " + Quote(e.name) + " item " +
                            std::to_string(item) + ": expected the count of " + property.name +
                            ", got " + Quote(std::string(first)));
          if (count < 0)
            throw ReadError("cannot parse PLY: element " + Quote(e.name) + " item " +
                            std::to_string(item) + " has a list with a negative count");
          if (static_cast<unsigned long long>(count) > tokens.left() / 2 + 1)
            too_many(e, item, static_cast<long double>(count));
          for (long long k = 0; k < count; ++k) {
            const std::string_view token = tokens.Next();
            if (token.empty()) truncated(e, item);
            if (!taken) continue;
            long long index = 0;
            if (!ParseInt(std::string(token), &index)) not_a_number(e, item, property, token);
            soup.indices.push_back(index);
          }
          if (taken) soup.starts.push_back(soup.indices.size());
          continue;
        }
        if (!property.list) {
          if (text.size() - p < SizeOf(property.type)) truncated(e, item);
          if (taken)
            point[static_cast<int>(property.role) - static_cast<int>(Role::kX)] =
                LoadBinary(text.data() + p, property.type, big_endian);
          p += SizeOf(property.type);
          continue;
        }
        const std::size_t count_size = SizeOf(property.count_type);
        if (text.size() - p < count_size) truncated(e, item);
        const double count = LoadBinary(text.data() + p, property.count_type, big_endian);
        p += count_size;
        if (count < 0)
          throw ReadError("cannot parse PLY: element " + Quote(e.name) + " item " +
                          std::to_string(item) + " has a list with a negative count");
        const std::size_t value_size = SizeOf(property.type);
        if (count > static_cast<double>((text.size() - p) / value_size))
          too_many(e, item, static_cast<long double>(count));
        const std::size_t n = static_cast<std::size_t>(count);
        if (taken) {
          for (std::size_t k = 0; k < n; ++k)
            soup.indices.push_back(static_cast<long long>(
                LoadBinary(text.data() + p + k * value_size, property.type, big_endian)));
          soup.starts.push_back(soup.indices.size());
        }
        p += n * value_size;
      }
      if (ascii) tokens.EndItem();
      if (is_vertex) soup.points.push_back(point);
    }
  }
  // Without positions every vertex would read as the origin (and every face as degenerate).
  if (vertex == nullptr) throw ReadError("cannot parse PLY: no vertex element");
  for (const auto& axis : {std::pair{"x", Role::kX}, {"y", Role::kY}, {"z", Role::kZ}}) {
    const auto it = std::find_if(vertex->properties.begin(), vertex->properties.end(),
                                 [&](const PlyProperty& q) { return q.role == axis.second; });
    if (it == vertex->properties.end())
      throw ReadError(std::string("cannot parse PLY: the vertex element has no property ") +
                      axis.first);
  }
  if (face != nullptr && face->count > 0 &&
      std::none_of(face->properties.begin(), face->properties.end(),
                   [&](const PlyProperty& q) { return q.role == Role::kIndices; }))
    throw ReadError(
        "cannot parse PLY: the face element has no list vertex_indices (or vertex_index)");
  return soup;
}

void PrecheckPly(const std::string& text) { ReadPly(text); }

}  // namespace trigrasp::internal
