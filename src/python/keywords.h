#pragma once

// The Python face of an option table (app/options.h): each option a keyword, its value checked
// against the option's type, the function's signature and docstring written from the table, an
// unknown keyword refused naming the nearest valid one.

#include <pybind11/pybind11.h>

#include <map>
#include <string>
#include <vector>

#include "app/options.h"

namespace trigrasp::python {

namespace py = pybind11;

// A parameter of a function that is not an option of the table: the mesh, an array.
struct Parameter {
  std::string name;
  std::string annotation;         // in the signature: "Mesh", "array"
  std::string doc;                // in the docstring
  std::string section;            // "" lists it before the sections
  std::string default_text = "";  // "" : required; else its default in the signature ("None")
};

// What a call gave: the parameters that are not options, and the options' values.
struct Call {
  std::map<std::string, py::object> parameters;  // given, or their defaults' None
  std::map<std::string, app::OptionValue> options;
};

// A function's signature over a table: positional parameters first, then keyword-only options.
class Signature {
 public:
  // `positional`: the parameters in order; an entry whose name is an option of the table is that
  // option taken positionally too (sample's evaluations). `returns`: the signature's return type.
  // `table` gives the options (those in Python) in its order, their types and defaults.
  Signature(std::string function, std::vector<Parameter> positional, const app::OptionTable& table,
            std::string returns);
  // The options of several tables (label's, one per planner): each name as the first table that
  // offers it in Python gives it, in the order they first appear.
  Signature(std::string function, std::vector<Parameter> positional,
            const std::vector<const app::OptionTable*>& tables, std::string returns);

  // Matches a call's arguments: raises TypeError (pybind11::type_error) for too many positional
  // arguments, a keyword that is not the function's ("plan() got an unexpected keyword argument
  // 'cone_edgez'; did you mean 'cone_edges'?"), a missing required argument or an option's value
  // of the wrong Python type ("fingers: expected an int, got str"), and InputError (ValueError)
  // "KEYWORD: why" for a value its type cannot hold.
  Call Bind(const py::args& args, const py::kwargs& kwargs) const;

  // Sets the call's options in *table (the one the caller's set-up is bound to) and checks them:
  // InputError "KEYWORD: why" for a value or a combination the options refuse.
  static void Apply(const Call& call, app::OptionTable* table);

  // The first line of the docstring: "plan(mesh: Mesh, *, fingers: int = 4, ...) -> Result".
  std::string Text() const;

  // The docstring: the signature, `intro` (a summary line, a blank line and prose), the
  // parameters before the sections, the sections with their options and parameters (each option's
  // doc, else its help, wrapped), then `outro`.
  std::string Doc(const std::string& intro, const std::string& outro) const;

 private:
  void AddOptions(const app::OptionTable& table);

  std::string function_;
  std::vector<Parameter> positional_;
  std::vector<app::Option> options_;             // the table's options offered in Python
  std::map<std::string, std::string> defaults_;  // option -> its default in the signature
  std::string returns_;
};

// The keyword of `words` nearest to `word`: the fewest edits (insertions, deletions,
// substitutions, transpositions of neighbours), then one that the word begins or that begins the
// word, then the first.
std::string Nearest(const std::string& word, const std::vector<std::string>& words);

}  // namespace trigrasp::python
