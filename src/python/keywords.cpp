#include "keywords.h"

#include <Python.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <optional>
#include <sstream>

#include "trigrasp/error.h"
#include "trigrasp/format_number.h"

namespace trigrasp::python {
namespace {

using app::Option;
using app::OptionType;
using app::OptionValue;

// The docstrings' columns: a keyword at 4, its text at 19, lines of at most 96.
constexpr std::size_t kIndent = 4;
constexpr std::size_t kTextColumn = 19;
constexpr std::size_t kDocWidth = 96;

// A keyword and its text as docstring lines: the text beside the keyword when it fits, below it
// otherwise.
std::string DocLines(const std::string& keyword, const std::string& text) {
  const std::vector<std::string> lines = app::WrapText(text, kDocWidth - kTextColumn);
  const std::string head = std::string(kIndent, ' ') + keyword;
  std::string out;
  std::size_t first = 0;
  if (head.size() + 2 <= kTextColumn) {
    out = head + std::string(kTextColumn - head.size(), ' ') + lines.front() + "\n";
    first = 1;
  } else {
    out = head + "\n";
  }
  for (std::size_t i = first; i < lines.size(); ++i) {
    out += std::string(kTextColumn, ' ') + lines[i] + "\n";
  }
  return out;
}

// str(value).
std::string Str(const py::handle& value) {
  return py::reinterpret_steal<py::object>(PyObject_Str(value.ptr())).cast<std::string>();
}

std::string TypeName(const py::handle& value) {
  return Str(py::type::handle_of(value).attr("__name__"));
}

// The Python annotation of an option's type.
std::string Annotation(const Option& o) {
  std::string type;
  switch (o.type) {
    case OptionType::kInteger:
    case OptionType::kCount:
    case OptionType::kSeed:
      type = "int";
      break;
    case OptionType::kNumber:
      type = "float";
      break;
    case OptionType::kSwitch:
      type = "bool";
      break;
    case OptionType::kChoice:
    case OptionType::kText:
      type = "str";
      break;
    case OptionType::kNameOrNumber:
      type = "str | float";
      break;
    case OptionType::kNumberOrText:
      type = "float | str";
      break;
    case OptionType::kIndexList:
      type = "str | list[int]";
      break;
  }
  return o.none_default ? type + " | None" : type;
}

// A default as Python writes it.
std::string PythonText(const OptionValue& value) {
  if (const bool* b = std::get_if<bool>(&value)) return *b ? "True" : "False";
  if (const long long* i = std::get_if<long long>(&value)) return std::to_string(*i);
  if (const std::uint64_t* u = std::get_if<std::uint64_t>(&value)) return std::to_string(*u);
  if (const double* x = std::get_if<double>(&value)) {
    std::string text = FormatShortest(*x);
    if (text.find_first_of(".en") == std::string::npos) text += ".0";
    return text;
  }
  return "'" + std::get<std::string>(value) + "'";
}

bool IsBool(const py::handle& value) {
  if (PyBool_Check(value.ptr())) return true;
  const std::string type = TypeName(value);
  return type == "bool_" || type == "bool";  // numpy's
}

bool IsInteger(const py::handle& value) { return !IsBool(value) && PyIndex_Check(value.ptr()); }

bool IsNumber(const py::handle& value) {
  return !IsBool(value) && !PyUnicode_Check(value.ptr()) && !PyBytes_Check(value.ptr()) &&
         (PyIndex_Check(value.ptr()) || PyFloat_Check(value.ptr()) ||
          PyObject_HasAttrString(value.ptr(), "__float__"));
}

// A number's text as a Python user writes it: "4", "0.7".
std::string NumberText(const py::handle& value) {
  if (IsInteger(value)) return Str(py::int_(py::reinterpret_borrow<py::object>(value)));
  return py::repr(py::float_(py::reinterpret_borrow<py::object>(value))).cast<std::string>();
}

[[noreturn]] void WrongType(const Option& o, const std::string& expected, const py::handle& value) {
  throw py::type_error(o.name + ": expected " + expected + ", got " + TypeName(value));
}

[[noreturn]] void WrongValue(const Option& o, const std::string& expected,
                             const py::handle& value) {
  throw InputError(o.name + ": expected " + expected + ", got " +
                   py::repr(value).cast<std::string>());
}

long long IntegerOf(const Option& o, const py::handle& value, long long lo, long long hi) {
  if (!IsInteger(value)) WrongType(o, "an int", value);
  const py::int_ i = py::reinterpret_steal<py::int_>(PyNumber_Index(value.ptr()));
  int overflow = 0;
  const long long x = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
  if (overflow != 0 || x < lo || x > hi) {
    throw InputError(o.name + ": out of range, got " + Str(i));
  }
  return x;
}

// The value of a keyword for its option, or nothing when it means "not given" (None for an
// option whose default is None; a switch's default).
std::optional<OptionValue> ValueOf(const Option& o, const py::handle& value) {
  if (value.is_none() && o.none_default) return std::nullopt;
  switch (o.type) {
    case OptionType::kInteger:
      return OptionValue(IntegerOf(o, value, INT_MIN, INT_MAX));
    case OptionType::kCount:
      return OptionValue(IntegerOf(o, value, LONG_MIN, LONG_MAX));
    case OptionType::kSeed: {
      if (!IsInteger(value)) WrongType(o, "an int", value);
      const py::int_ i = py::reinterpret_steal<py::int_>(PyNumber_Index(value.ptr()));
      const unsigned long long x = PyLong_AsUnsignedLongLong(i.ptr());
      if (PyErr_Occurred()) {
        PyErr_Clear();
        throw InputError(o.name + ": expected a non-negative integer, got " + Str(i));
      }
      return OptionValue(static_cast<std::uint64_t>(x));
    }
    case OptionType::kNumber: {
      if (!IsNumber(value)) WrongType(o, "a float", value);
      const double x = py::float_(py::reinterpret_borrow<py::object>(value)).cast<double>();
      if (!std::isfinite(x))
        throw InputError(o.name + ": expected a finite number, got " + FormatFull(x));
      return OptionValue(x);
    }
    case OptionType::kSwitch: {
      if (!IsBool(value)) WrongType(o, "a bool", value);
      const bool on = py::bool_(py::reinterpret_borrow<py::object>(value)).cast<bool>();
      if (on != o.switch_value) return std::nullopt;  // the default
      return OptionValue(on);
    }
    case OptionType::kChoice:
      if (!PyUnicode_Check(value.ptr())) WrongType(o, "a str", value);
      return OptionValue(value.cast<std::string>());
    case OptionType::kText:
      if (PyUnicode_Check(value.ptr())) return OptionValue(value.cast<std::string>());
      if (PyObject_HasAttrString(value.ptr(), "__fspath__")) {
        return OptionValue(Str(py::module_::import("os").attr("fspath")(value)));
      }
      WrongType(o, "a str", value);
    case OptionType::kNameOrNumber:
      if (PyUnicode_Check(value.ptr())) return OptionValue(value.cast<std::string>());
      if (IsNumber(value)) return OptionValue(NumberText(value));
      WrongValue(o, app::OneOf([&] {
                   std::vector<std::string> names = o.choices;
                   names.push_back("a number");
                   return names;
                 }()),
                 value);
    case OptionType::kNumberOrText:
      if (PyUnicode_Check(value.ptr())) return OptionValue(value.cast<std::string>());
      if (IsNumber(value)) return OptionValue(NumberText(value));
      WrongValue(o, "a number or a str", value);
    case OptionType::kIndexList: {
      if (PyUnicode_Check(value.ptr())) return OptionValue(value.cast<std::string>());
      std::string expected = "a list of integers";
      for (auto it = o.choices.rbegin(); it != o.choices.rend(); ++it) {
        expected = "\"" + *it + "\" or " + expected;
      }
      if (!PyList_Check(value.ptr()) && !PyTuple_Check(value.ptr())) {
        WrongValue(o, expected, value);
      }
      std::string text;
      for (const py::handle item : value.cast<py::sequence>()) {
        if (!IsInteger(item)) WrongValue(o, expected, value);
        text += (text.empty() ? "" : ",") + Str(py::int_(py::reinterpret_borrow<py::object>(item)));
      }
      return OptionValue(text);
    }
  }
  return std::nullopt;
}

}  // namespace

std::string Nearest(const std::string& word, const std::vector<std::string>& words) {
  // Of keywords as many edits away, one that the word begins (or that begins the word) is
  // nearer: "group" means group_size rather than W, five edits away both.
  auto related = [&](const std::string& w) {
    return w.compare(0, word.size(), word) == 0 || word.compare(0, w.size(), w) == 0;
  };
  std::string best;
  std::pair<std::size_t, bool> best_rank(std::string::npos, true);
  for (const std::string& w : words) {
    // Optimal string alignment distance.
    const std::size_t n = word.size(), m = w.size();
    std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
    for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= n; ++i) {
      for (std::size_t j = 1; j <= m; ++j) {
        const std::size_t cost = word[i - 1] == w[j - 1] ? 0 : 1;
        d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
        if (i > 1 && j > 1 && word[i - 1] == w[j - 2] && word[i - 2] == w[j - 1]) {
          d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
      }
    }
    const std::pair<std::size_t, bool> rank(d[n][m], !related(w));
    if (rank < best_rank) {
      best_rank = rank;
      best = w;
    }
  }
  return best;
}

Signature::Signature(std::string function, std::vector<Parameter> positional,
                     const app::OptionTable& table, std::string returns)
    : Signature(std::move(function), std::move(positional),
                std::vector<const app::OptionTable*>{&table}, std::move(returns)) {}

Signature::Signature(std::string function, std::vector<Parameter> positional,
                     const std::vector<const app::OptionTable*>& tables, std::string returns)
    : function_(std::move(function)),
      positional_(std::move(positional)),
      returns_(std::move(returns)) {
  for (const app::OptionTable* t : tables) AddOptions(*t);
}

void Signature::AddOptions(const app::OptionTable& table) {
  for (const Option& o : table.options()) {
    if (!o.in_python()) continue;
    if (std::any_of(options_.begin(), options_.end(),
                    [&](const Option& x) { return x.name == o.name; })) {
      continue;
    }
    options_.push_back(o);
    if (o.none_default) {
      defaults_[o.name] = "None";
    } else if (o.type == OptionType::kSwitch) {
      defaults_[o.name] = o.switch_value ? "False" : "True";
    } else if (const auto value = table.Value(o.name)) {
      defaults_[o.name] = PythonText(*value);
    }
  }
}

Call Signature::Bind(const py::args& args, const py::kwargs& kwargs) const {
  auto option = [&](const std::string& name) -> const Option* {
    for (const Option& o : options_) {
      if (o.name == name) return &o;
    }
    return nullptr;
  };
  Call call;
  auto take = [&](const std::string& name, const py::handle& value) {
    if (const Option* o = option(name)) {
      if (const auto v = ValueOf(*o, value)) call.options[name] = *v;
    } else {
      call.parameters[name] = py::reinterpret_borrow<py::object>(value);
    }
  };
  if (args.size() > positional_.size()) {
    throw py::type_error(function_ + "() takes " + std::to_string(positional_.size()) +
                         " positional argument" + (positional_.size() == 1 ? "" : "s") + " but " +
                         std::to_string(args.size()) + " were given");
  }
  std::vector<std::string> given;
  for (std::size_t i = 0; i < args.size(); ++i) {
    take(positional_[i].name, args[i]);
    given.push_back(positional_[i].name);
  }
  for (const auto& [key, value] : kwargs) {
    const std::string name = key.cast<std::string>();
    const bool is_positional = std::any_of(positional_.begin(), positional_.end(),
                                           [&](const Parameter& p) { return p.name == name; });
    if (!is_positional && option(name) == nullptr) {
      std::vector<std::string> valid;
      for (const Parameter& p : positional_) valid.push_back(p.name);
      for (const Option& o : options_) valid.push_back(o.name);
      throw py::type_error(function_ + "() got an unexpected keyword argument '" + name +
                           "'; did you mean '" + Nearest(name, valid) + "'?");
    }
    if (std::find(given.begin(), given.end(), name) != given.end()) {
      throw py::type_error(function_ + "() got multiple values for argument '" + name + "'");
    }
    take(name, value);
    given.push_back(name);
  }
  for (const Parameter& p : positional_) {
    const bool required = p.default_text.empty() && option(p.name) == nullptr;
    const bool required_option = option(p.name) != nullptr && option(p.name)->required;
    if ((required || required_option) &&
        std::find(given.begin(), given.end(), p.name) == given.end()) {
      throw py::type_error(function_ + "() missing required argument: '" + p.name + "'");
    }
  }
  for (const Option& o : options_) {
    if (o.required && std::find(given.begin(), given.end(), o.name) == given.end()) {
      throw py::type_error(function_ + "() missing required argument: '" + o.name + "'");
    }
  }
  return call;
}

void Signature::Apply(const Call& call, app::OptionTable* table) {
  try {
    table->Set(call.options);
    table->Validate();
  } catch (const OptionError& e) {
    throw InputError(e.option() + ": " + e.what());
  }
}

std::string Signature::Text() const {
  auto is_option = [&](const std::string& name) {
    return std::any_of(options_.begin(), options_.end(),
                       [&](const Option& o) { return o.name == name; });
  };
  std::vector<std::string> items;
  for (const Parameter& p : positional_) {
    if (is_option(p.name)) {
      const Option& o = *std::find_if(options_.begin(), options_.end(),
                                      [&](const Option& x) { return x.name == p.name; });
      items.push_back(p.name + ": " + Annotation(o));
    } else {
      items.push_back(p.name + ": " + p.annotation +
                      (p.default_text.empty() ? "" : " = " + p.default_text));
    }
  }
  bool star = false;
  for (const Option& o : options_) {
    if (std::any_of(positional_.begin(), positional_.end(),
                    [&](const Parameter& p) { return p.name == o.name; })) {
      continue;
    }
    if (!star) items.push_back("*");
    star = true;
    const auto d = defaults_.find(o.name);
    items.push_back(o.name + ": " + Annotation(o) +
                    (d == defaults_.end() ? "" : " = " + d->second));
  }
  std::string text = function_ + "(";
  for (std::size_t i = 0; i < items.size(); ++i) text += (i ? ", " : "") + items[i];
  return text + ") -> " + returns_;
}

std::string Signature::Doc(const std::string& intro, const std::string& outro) const {
  std::string doc = Text() + "\n\n" + intro;
  if (doc.back() != '\n') doc += "\n";
  // The parameters outside the sections, then the sections: the parameters' first, then the
  // options', each in order.
  std::string before;
  std::vector<std::string> sections;
  for (const Parameter& p : positional_) {
    if (std::any_of(options_.begin(), options_.end(),
                    [&](const Option& o) { return o.name == p.name; })) {
      continue;
    }
    if (p.section.empty()) {
      before += DocLines(p.name, p.doc);
    } else if (std::find(sections.begin(), sections.end(), p.section) == sections.end()) {
      sections.push_back(p.section);
    }
  }
  for (const Option& o : options_) {
    if (std::find(sections.begin(), sections.end(), o.section) == sections.end()) {
      sections.push_back(o.section);
    }
  }
  if (!before.empty()) doc += "\n" + before;
  for (const std::string& section : sections) {
    const std::size_t title_end = section.find('\n');
    doc += "\n" + section.substr(0, title_end) + "\n";
    if (title_end != std::string::npos) {
      for (const std::string& line :
           app::WrapText(section.substr(title_end + 1), kDocWidth - kIndent)) {
        doc += std::string(kIndent, ' ') + line + "\n";
      }
    }
    for (const Parameter& p : positional_) {
      if (p.section == section) doc += DocLines(p.name, p.doc);
    }
    for (const Option& o : options_) {
      if (o.section != section) continue;
      const std::string text = o.doc.empty() ? o.help : o.doc;
      doc += DocLines(o.name, text);
    }
  }
  if (!outro.empty()) doc += "\n" + outro;
  while (!doc.empty() && doc.back() == '\n') doc.pop_back();
  return doc;
}

}  // namespace trigrasp::python
