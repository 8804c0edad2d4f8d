#include "cli/flags.h"

#include <algorithm>
#include <sstream>

#include "trigrasp/error.h"

namespace trigrasp::cli {
namespace {

// A flag as --help lists it: "--fingers N".
std::string Head(const Flag& f) { return f.name + (f.value.empty() ? "" : " " + f.value); }

// `text` as lines of at most `width` characters (a longer word alone on its line), broken at
// spaces; a line break in `text` always starts a new line.
std::vector<std::string> Wrap(const std::string& text, size_t width) {
  std::vector<std::string> lines;
  std::istringstream paragraphs(text);
  std::string paragraph;
  while (std::getline(paragraphs, paragraph)) {
    std::istringstream words(paragraph);
    std::string word, line;
    while (words >> word) {
      if (!line.empty() && line.size() + 1 + word.size() > width) {
        lines.push_back(line);
        line.clear();
      }
      line += (line.empty() ? "" : " ") + word;
    }
    lines.push_back(line);
  }
  return lines;
}

}  // namespace

std::vector<Flag> InSection(const std::string& section, std::vector<Flag> flags) {
  for (Flag& f : flags) f.section = section;
  return flags;
}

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
  // The sections in the order of their first listed flag.
  std::vector<std::string> sections;
  size_t column = 0;
  for (const Flag& f : flags_) {
    if (f.help.empty()) continue;
    if (std::find(sections.begin(), sections.end(), f.section) == sections.end()) {
      sections.push_back(f.section);
    }
    column = std::max(column, 2 + Head(f).size() + 2);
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
        for (const std::string& line : Wrap(section.substr(title_end + 1), kHelpWidth - 2)) {
          out << "  " << line << "\n";
        }
      }
    }
    for (const Flag& f : flags_) {
      if (f.help.empty() || f.section != section) continue;
      const std::string head = "  " + Head(f);
      bool first = true;
      for (const std::string& line : Wrap(f.help, width)) {
        out << (first ? head + std::string(column - head.size(), ' ') : std::string(column, ' '))
            << line << "\n";
        first = false;
      }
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
