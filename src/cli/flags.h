#pragma once

// The command line's face of an option table (app/options.h): each option a flag, read from its
// text in the option's type, listed in --help by section, and named by its flag in messages.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "app/options.h"
#include "cli/args.h"
#include "trigrasp/error.h"

namespace trigrasp::cli {

// The width --help text is wrapped to (the project's line length).
inline constexpr size_t kHelpWidth = 100;

// The options as help lines, grouped by section: the sections in the order of their first listed
// option, each a title line ("The planner:"), its note, and its options in order,
// "  --fingers N    contacts n (default 4)\n", with a blank line between sections. The text
// starts in one column for all (two spaces after the longest flag with its value) and is wrapped
// at word boundaries to kHelpWidth columns; a line break in an option's help starts a new line.
// Options without help are not listed.
std::string HelpText(const std::vector<app::Option>& options);

class FlagTable {
 public:
  // The flags of *table's command-line options. The table must outlive this.
  explicit FlagTable(app::OptionTable* table) : table_(table) {}

  // Parses argv against the flags (--help is always a switch), reads each given flag's value in
  // its option's type and sets the options (OptionTable::Set). Throws InputError "FLAG: why" for
  // a bad value, and for an unknown flag "unknown option --x (see --help)". With --help nothing is
  // set.
  Args Parse(const std::vector<std::string>& argv) const;

  // Throws InputError "FLAG: required" for a required option not given, then the table's checks'
  // errors with their options' flags (OptionTable::Validate).
  void Validate(const Args& args) const;

  // The command-line options as help lines (HelpText).
  std::string Help() const;

  // Runs `body`, naming by its flag the option an OptionError it throws names (what the library
  // finds where it is called: a torque scale out of range for the mesh).
  int Run(const std::function<int()>& body) const;

  // "FLAG: message" of an OptionError (its option's flag, or its name when the table has none).
  std::string Message(const OptionError& e) const;

 private:
  app::OptionTable* table_;
};

}  // namespace trigrasp::cli
