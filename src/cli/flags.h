#pragma once

#include <cstddef>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "cli/args.h"

namespace trigrasp::cli {

// The width --help text is wrapped to (the project's line length).
inline constexpr size_t kHelpWidth = 100;

// One command-line flag and the library field(s) it sets. The library validates its options in
// its own words, naming the field at the start of the message ("fingers must be at least 2, got
// 1"); the table turns that into the flag the user typed ("--fingers: fingers must be ...").
struct Flag {
  std::string name;   // "--fingers"
  std::string value;  // what follows it in --help ("N"); empty for a switch
  // The library fields it sets, as the library's messages name them ("fingers"; --step sets
  // "initial_step" and "max_step"). Empty for the command line's own concepts (--out, --episodes).
  std::vector<std::string> fields;
  // Its --help text; a line break starts an indented continuation line. Empty: accepted, not
  // listed.
  std::string help;
  // Called when the flag is given: reads its value from args (args.Int(name, ...) etc., which
  // check the syntax) into the options it sets.
  std::function<void(const Args& args, const std::string& name)> set;
  // The section of --help it is listed in, by concern ("The grasp model"): its title, then
  // optionally a line break and a note printed under the title. Set with InSection.
  std::string section = "";
};

// `flags`, each listed in `section` (Flag::section).
std::vector<Flag> InSection(const std::string& section, std::vector<Flag> flags);

// The flags of one command: what Args accepts, what --help lists, and the one place where a flag
// meets the library field it sets.
class FlagTable {
 public:
  FlagTable() = default;
  explicit FlagTable(std::vector<Flag> flags) { Add(std::move(flags)); }
  void Add(std::vector<Flag> flags);
  void Add(const FlagTable& other) { Add(other.flags_); }

  // Parses argv against the table (--help is always a switch) and calls `set` of every flag
  // given, in table order. Throws InputError for an unknown flag or a bad value.
  Args Parse(const std::vector<std::string>& argv) const;

  // The listed flags as help lines, grouped by section: the sections in the order of their
  // first flag, each a title line ("The planner:"), its note, and its flags in table order,
  // "  --fingers N    contacts n (default 4)\n", with a blank line between sections. The text
  // starts in one column for the whole table (two spaces after the longest flag with its value)
  // and is wrapped at word boundaries to kHelpWidth columns; a line break in a flag's help starts
  // a new line.
  std::string Help() const;

  // The flags of the table, in table order.
  const std::vector<Flag>& flags() const { return flags_; }

  // "FLAG: message" when the message starts with a field that a flag of the table sets (the
  // field, then a space); the message unchanged otherwise.
  std::string Translate(const std::string& message) const;

  // Throws InputError(Translate(error)) when `valid` is false: for `options.IsValid(&error)`.
  void Require(bool valid, const std::string& error) const;

  // Runs `body`, translating the message of an InputError it throws: for the checks the library
  // makes where it is called (SampleGrasps' evaluations, the cloud's neighbourhood).
  int Run(const std::function<int()>& body) const;

 private:
  std::vector<Flag> flags_;
};

}  // namespace trigrasp::cli
