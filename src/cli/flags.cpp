#include "cli/flags.h"

#include <algorithm>
#include <sstream>

#include "trigrasp/error.h"

namespace trigrasp::cli {
namespace {

// Help text starts in this column: "  --torque-scale S   " is the longest flag with its value.
constexpr size_t kHelpColumn = 23;

}  // namespace

void FlagTable::Add(std::vector<Flag> flags) {
  for (Flag& f : flags) flags_.push_back(std::move(f));
}

Args FlagTable::Parse(const std::vector<std::string>& argv) const {
  std::set<std::string> value_flags, switches;
  for (const Flag& f : flags_) (f.value.empty() ? switches : value_flags).insert(f.name);
  Args args(argv, value_flags, switches);
  if (args.help()) return args;
  for (const Flag& f : flags_) {
    if (args.Has(f.name)) f.set(args, f.name);
  }
  return args;
}

std::string FlagTable::Help() const {
  std::ostringstream out;
  for (const Flag& f : flags_) {
    if (f.help.empty()) continue;
    std::string head = "  " + f.name + (f.value.empty() ? "" : " " + f.value);
    head.append(head.size() + 2 > kHelpColumn ? 2 : kHelpColumn - head.size(), ' ');
    std::istringstream lines(f.help);
    std::string line;
    bool first = true;
    while (std::getline(lines, line)) {
      out << (first ? head : std::string(kHelpColumn, ' ')) << line << "\n";
      first = false;
    }
  }
  return out.str();
}

std::string FlagTable::Translate(const std::string& message) const {
  for (const Flag& f : flags_) {
    for (const std::string& field : f.fields) {
      if (message.size() > field.size() && message.compare(0, field.size(), field) == 0 &&
          message[field.size()] == ' ') {
        return f.name + ": " + message;
      }
    }
  }
  return message;
}

void FlagTable::Require(bool valid, const std::string& error) const {
  if (!valid) throw InputError(Translate(error));
}

int FlagTable::Run(const std::function<int()>& body) const {
  try {
    return body();
  } catch (const InputError& e) {
    const std::string message = Translate(e.what());
    if (message == e.what()) throw;
    throw InputError(message);
  }
}

}  // namespace trigrasp::cli
