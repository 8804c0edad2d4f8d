#include "cli/flags.h"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>

namespace trigrasp::cli {
namespace {

using app::Option;
using app::OptionType;
using app::OptionValue;

// An option as --help lists it: "--fingers N".
std::string Head(const Option& o) { return o.flag + (o.metavar.empty() ? "" : " " + o.metavar); }

bool OnCommandLine(const Option& o) { return !o.flag.empty(); }

// The value of a given flag, read from its text as its option's type says.
OptionValue ValueOf(const Option& o, const Args& args) {
  switch (o.type) {
    case OptionType::kInteger:
      return static_cast<long long>(args.Int(o.flag, 0));
    case OptionType::kCount:
      return static_cast<long long>(args.Long(o.flag, 0));
    case OptionType::kSeed:
      return args.Seed(o.flag, 0);
    case OptionType::kNumber:
      return args.Double(o.flag, 0.0);
    case OptionType::kSwitch:
      return o.switch_value;
    case OptionType::kChoice:
    case OptionType::kText:
    case OptionType::kNameOrNumber:
    case OptionType::kNumberOrText:
    case OptionType::kIndexList:
      return args.String(o.flag, "");
  }
  return args.String(o.flag, "");
}

}  // namespace

std::string HelpText(const std::vector<Option>& options) {
  // The sections in the order of their first listed option.
  std::vector<std::string> sections;
  size_t column = 0;
  for (const Option& o : options) {
    if (!o.listed() || !OnCommandLine(o)) continue;
    if (std::find(sections.begin(), sections.end(), o.section) == sections.end()) {
      sections.push_back(o.section);
    }
    column = std::max(column, 2 + Head(o).size() + 2);
  }
  const size_t width = kHelpWidth > column + 20 ? kHelpWidth - column : 20;
  std::ostringstream out;
  for (size_t s = 0; s < sections.size(); ++s) {
    if (s > 0) out << "\n";
    const std::string& section = sections[s];
    if (!section.empty()) {
      const size_t title_end = section.find('\n');
      out << section.substr(0, title_end) << ":\n";
      if (title_end != std::string::npos) {
        for (const std::string& line :
             app::WrapText(section.substr(title_end + 1), kHelpWidth - 2)) {
          out << "  " << line << "\n";
        }
      }
    }
    for (const Option& o : options) {
      if (!o.listed() || !OnCommandLine(o) || o.section != section) continue;
      const std::string head = "  " + Head(o);
      bool first = true;
      for (const std::string& line : app::WrapText(o.help, width)) {
        out << (first ? head + std::string(column - head.size(), ' ') : std::string(column, ' '))
            << line << "\n";
        first = false;
      }
    }
  }
  return out.str();
}

Args FlagTable::Parse(const std::vector<std::string>& argv) const {
  std::set<std::string> value_flags, switches;
  for (const Option& o : table_->options()) {
    if (!OnCommandLine(o)) continue;
    (o.type == OptionType::kSwitch ? switches : value_flags).insert(o.flag);
  }
  Args args(argv, value_flags, switches);
  if (args.help()) return args;
  std::map<std::string, OptionValue> given;
  for (const Option& o : table_->options()) {
    if (OnCommandLine(o) && args.Has(o.flag)) given.emplace(o.name, ValueOf(o, args));
  }
  try {
    table_->Set(given);
  } catch (const OptionError& e) {
    throw InputError(Message(e));
  }
  return args;
}

void FlagTable::Validate(const Args& args) const {
  for (const Option& o : table_->options()) {
    if (o.required && OnCommandLine(o) && !args.Has(o.flag)) {
      throw InputError(o.flag + ": " + o.required_message);
    }
  }
  try {
    table_->Validate();
  } catch (const OptionError& e) {
    throw InputError(Message(e));
  }
}

std::string FlagTable::Help() const { return HelpText(table_->options()); }

int FlagTable::Run(const std::function<int()>& body) const {
  try {
    return body();
  } catch (const OptionError& e) {
    throw InputError(Message(e));
  }
}

std::string FlagTable::Message(const OptionError& e) const {
  const Option* o = table_->Find(e.option());
  return (o != nullptr && OnCommandLine(*o) ? o->flag : e.option()) + ": " + e.what();
}

}  // namespace trigrasp::cli
