#include "cli/args.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "trigrasp/error.h"

namespace trigrasp::cli {

Args::Args(const std::vector<std::string>& args, const std::set<std::string>& value_flags,
           const std::set<std::string>& switches) {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.size() > 2 && a.compare(0, 2, "--") == 0) {
      std::string flag = a, value;
      bool has_inline = false;
      if (const auto eq = a.find('='); eq != std::string::npos) {
        flag = a.substr(0, eq);
        value = a.substr(eq + 1);
        has_inline = true;
      }
      if (flag == "--help" || switches.count(flag)) {
        if (has_inline) throw InputError(flag + ": takes no value");
        if (!switches_given_.insert(flag).second && flag != "--help")
          throw InputError(flag + ": given twice");
      } else if (value_flags.count(flag)) {
        if (!has_inline) {
          if (i + 1 >= args.size()) throw InputError(flag + ": missing value");
          value = args[++i];
        }
        // The last of two would win silently; which one was meant is the user's to say.
        if (const auto it = values_.find(flag); it != values_.end())
          throw InputError(flag + ": given twice ('" + it->second + "', then '" + value + "')");
        values_[flag] = value;
      } else {
        throw InputError("unknown option " + flag + " (see --help)");
      }
    } else {
      positionals_.push_back(a);
    }
  }
}

bool Args::Has(const std::string& flag) const {
  return switches_given_.count(flag) || values_.count(flag);
}

std::optional<std::string> Args::Value(const std::string& flag) const {
  auto it = values_.find(flag);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::string Args::String(const std::string& flag, const std::string& fallback) const {
  return Value(flag).value_or(fallback);
}

double Args::Double(const std::string& flag, double fallback) const {
  auto v = Value(flag);
  if (!v) return fallback;
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(v->c_str(), &end);
  if (v->empty() || *end != '\0' || errno == ERANGE || !std::isfinite(x))
    throw InputError(flag + ": expected a number, got '" + *v + "'");
  return x;
}

long Args::Long(const std::string& flag, long fallback) const {
  auto v = Value(flag);
  if (!v) return fallback;
  errno = 0;
  char* end = nullptr;
  const long x = std::strtol(v->c_str(), &end, 10);
  if (v->empty() || *end != '\0' || errno == ERANGE)
    throw InputError(flag + ": expected an integer, got '" + *v + "'");
  return x;
}

int Args::Int(const std::string& flag, int fallback) const {
  const long x = Long(flag, fallback);
  if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max())
    throw InputError(flag + ": out of range, got '" + *Value(flag) + "'");
  return static_cast<int>(x);
}

std::uint64_t Args::Seed(const std::string& flag, std::uint64_t fallback) const {
  auto v = Value(flag);
  if (!v) return fallback;
  errno = 0;
  char* end = nullptr;
  const unsigned long long x = std::strtoull(v->c_str(), &end, 10);
  if (v->empty() || (*v)[0] == '-' || *end != '\0' || errno == ERANGE)
    throw InputError(flag + ": expected a non-negative integer, got '" + *v + "'");
  return static_cast<std::uint64_t>(x);
}

}  // namespace trigrasp::cli
