#pragma once

// Options as data: each command's options are one table of descriptors (name, type, default,
// texts, section) bound to the fields they set. The command line builds its flags and --help from
// a table, the Python module its keywords, type checks and docstrings; both hand the values over
// typed, and the table sets and checks them, so that a command behaves alike in both and a message
// names the option (docs/design.md, "Layers").

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "trigrasp/check.h"

namespace trigrasp::app {

// What an option's value is: how the command line reads its text, and what Python accepts.
enum class OptionType {
  kInteger,       // an int
  kCount,         // a long
  kSeed,          // a non-negative 64-bit integer
  kNumber,        // a finite double
  kSwitch,        // on or off: on the command line a switch, which sets Option::switch_value
  kChoice,        // one of Option::choices
  kText,          // any text (a path)
  kNameOrNumber,  // one of Option::choices or a number, as text (a torque scale)
  kNumberOrText,  // a number or a text such as "0.05rho", as text (a torsion)
  kIndexList,     // one of Option::choices or indices "4,1,2,3"; Python also takes a list of ints
};

// A value as a face hands it over: bool for kSwitch, long long for kInteger and kCount, uint64 for
// kSeed, double for kNumber, and the text for the others.
using OptionValue = std::variant<bool, long long, std::uint64_t, double, std::string>;

// The faces an option is offered in.
enum class Face {
  kBoth,
  kCommandLine,  // the command's result files (--out, --force): no Python keyword
};

// One option's descriptor. What it sets is bound by OptionTable::Add.
struct Option {
  std::string name;  // the Python keyword and the name in messages of both faces: "cone_edges"
  std::string flag;  // the command line's flag: "--cone-edges", "--no-prune"
  OptionType type = OptionType::kText;
  std::string metavar;               // what follows the flag in --help ("M"); "" for a switch
  std::vector<std::string> choices;  // kChoice, kNameOrNumber, kIndexList: the names it takes
  bool switch_value = true;          // kSwitch: what the switch sets (--no-prune: false)
  // The --help text (a line break starts a new line); "" for an option that is accepted only to
  // be refused (`refusal`) or only read before the table is made.
  std::string help;
  std::string doc;  // the Python docstring's text, where it is not `help`'s
  // The section of --help and of the docstrings it is listed in, by concern: its title, then
  // optionally a line break and a note printed under the title.
  std::string section;
  bool required = false;
  std::string required_message = "required";  // what a face says when it is missing
  // Python's default is None, which means "not given" (the command line's "not on the line").
  bool none_default = false;
  Face face = Face::kBoth;
  // Not empty: the command accepts the option only to refuse it with this message, since a run
  // that silently ignored it would not be the run asked for. Python does not offer it.
  std::string refusal;

  bool listed() const { return !help.empty(); }
  bool in_python() const { return face == Face::kBoth && refusal.empty(); }
};

// An option bound to a field of a target of type T (a library or application options struct).
template <typename T>
struct OptionSpec {
  Option option;
  // Sets the field from a value of the option's type. Throws InputError in the library's words
  // for a value the field cannot take ("unknown metric 'l2' (expected l1 or linf)"); the table
  // names the option.
  std::function<void(const OptionValue&, T*)> set = nullptr;
  // The value the field holds (a face's default), when it has one to show; may be empty.
  std::function<OptionValue(const T&)> get = nullptr;
  // This option's own check, run when it is given, after it and every option before it in the
  // table were set; says why in *error.
  std::function<bool(const T&, std::string*)> check = nullptr;
};

// The options of one concern over one target, and the target's own check (its IsValid).
template <typename T>
struct OptionGroup {
  std::vector<OptionSpec<T>> options;
  // Checks with one name are one check (groups over one struct share its IsValid).
  std::string check_name;
  std::function<bool(const T&, std::string*)> is_valid;

  // The option named `name` (it must be there).
  OptionSpec<T>& operator[](const std::string& name);
  // The group without the options named.
  OptionGroup Without(const std::vector<std::string>& names) &&;
  // The group with every option in `section`.
  OptionGroup In(const std::string& section) &&;
};

// The options of a command, in the order of --help and of the docstrings, each bound to its
// target. Set them (OptionTable::Set), then check them (Validate). The targets must outlive the
// table.
class OptionTable {
 public:
  OptionTable() = default;

  // Appends the group's options, bound to *target.
  template <typename T>
  void Add(OptionGroup<T> group, T* target);

  // Appends the options of `other`, bound as they are, and its checks.
  void Append(OptionTable other);

  // Makes the options named accepted only to be refused with `message` (unlisted; not in Python).
  void Refuse(const std::vector<std::string>& names, const std::string& message);
  // Removes the options named.
  void Remove(const std::vector<std::string>& names);

  const std::vector<Option>& options() const { return options_; }
  // The option named `name`, or null.
  const Option* Find(const std::string& name) const;
  Option& operator[](const std::string& name);  // it must be there
  // The option whose flag is `flag`, or null.
  const Option* FindFlag(const std::string& flag) const;

  // The value the option's field holds now (before Set: its default), when it shows one.
  std::optional<OptionValue> Value(const std::string& name) const;

  // Sets the given options (by name) in table order. Throws OptionError naming the option for a
  // value its field refuses (and for a refused option), and InputError for a name the table does
  // not hold. Records which option made a check fail, for Validate.
  void Set(const std::map<std::string, OptionValue>& given);

  // Throws for the first check that fails: an option's own check (OptionError naming it), then
  // each target's IsValid (OptionError naming the first of its options given since it last
  // passed it, else the last of its options given, or InputError when none was given).
  void Validate() const;

 private:
  struct Check {
    std::string name;
    std::function<bool(std::string*)> is_valid;
  };
  struct Binding {
    std::function<void(const OptionValue&)> set;
    std::function<std::optional<OptionValue>()> get;
    std::function<bool(std::string*)> check;
    int target_check = -1;  // index into checks_
  };
  int CheckIndex(const std::string& name, std::function<bool(std::string*)> is_valid);
  std::size_t IndexOf(const std::string& name) const;

  std::vector<Option> options_;
  std::vector<Binding> bindings_;  // one per option
  std::vector<Check> checks_;
  // What Set found: the first own check that failed, and per target check the option to blame.
  std::optional<std::pair<std::string, std::string>> failed_;
  std::vector<std::string> culprits_;
  std::vector<std::string> last_given_;
};

// A descriptor with these names, type and texts (the other fields at their defaults).
Option MakeOption(std::string name, std::string flag, OptionType type, std::string metavar,
                  std::string help, std::string section);

// The value of a kChoice option among `choices`, or InputError "expected a or b, got 'x'".
const std::string& Choose(const OptionValue& value, const std::vector<std::string>& choices);

// "a", "a or b", "a, b or c".
std::string OneOf(const std::vector<std::string>& names);

// `text` as lines of at most `width` characters (a longer word alone on its line), broken at
// spaces; a line break in `text` always starts a new line. For --help and the docstrings alike.
std::vector<std::string> WrapText(const std::string& text, std::size_t width);

// ---- Implementation of the templates.

template <typename T>
OptionSpec<T>& OptionGroup<T>::operator[](const std::string& name) {
  for (OptionSpec<T>& spec : options) {
    if (spec.option.name == name) return spec;
  }
  TRIGRASP_CHECK(false, ("no option " + name + " in the group").c_str());
}

template <typename T>
OptionGroup<T> OptionGroup<T>::Without(const std::vector<std::string>& names) && {
  std::vector<OptionSpec<T>> kept;
  for (OptionSpec<T>& spec : options) {
    bool drop = false;
    for (const std::string& name : names) drop = drop || spec.option.name == name;
    if (!drop) kept.push_back(std::move(spec));
  }
  OptionGroup<T> group = std::move(*this);
  group.options = std::move(kept);
  return group;
}

template <typename T>
OptionGroup<T> OptionGroup<T>::In(const std::string& section) && {
  OptionGroup<T> group = std::move(*this);
  for (OptionSpec<T>& spec : group.options) spec.option.section = section;
  return group;
}

template <typename T>
void OptionTable::Add(OptionGroup<T> group, T* target) {
  int check = -1;
  if (group.is_valid) {
    auto is_valid = group.is_valid;
    check = CheckIndex(group.check_name,
                       [is_valid, target](std::string* error) { return is_valid(*target, error); });
  }
  for (OptionSpec<T>& spec : group.options) {
    Binding b;
    auto set = spec.set;
    b.set = [set, target](const OptionValue& value) { set(value, target); };
    if (spec.get) {
      auto get = spec.get;
      b.get = [get, target]() -> std::optional<OptionValue> { return get(*target); };
    }
    if (spec.check) {
      auto own = spec.check;
      b.check = [own, target](std::string* error) { return own(*target, error); };
    }
    b.target_check = check;
    options_.push_back(std::move(spec.option));
    bindings_.push_back(std::move(b));
  }
}

}  // namespace trigrasp::app
