#pragma once

// What the modules of smooth and plan-cloud share: results read from a command's record (the
// record, kept for to_dict(), and its fields and arrays, each built once when the result is made),
// the running of one episode or a batch, and file arguments.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/mesh_input.h"
#include "batch.h"
#include "keywords.h"

namespace trigrasp::python {

namespace py = pybind11;

struct RecordResult {
  nlohmann::json record;
  // Fields of the record, by name: numbers (float; None when the record holds null or has no such
  // field), flags, texts and arrays (read-only numpy arrays).
  std::map<std::string, py::object> fields;
};

// `a` made read-only.
py::object ReadOnly(py::array a);

// The record's field `key`: a number as float (null as None), a bool, an int, a str; None when
// absent.
py::object FieldOf(const nlohmann::json& record, const std::string& key);

// (n, 3) float64 of each contact's `key` (a [x, y, z]); (n,) int64 of each contact's integer
// `key` (-1 where a contact has none); (n, 2) float64 of each contact's pair `key` (nan where
// none). `at` finds the object in a contact holding the field (the contact itself by default).
py::object ContactPoints(
    const nlohmann::json& contacts, const std::string& key,
    const std::function<const nlohmann::json*(const nlohmann::json&)>& at = nullptr);
py::object ContactIndices(
    const nlohmann::json& contacts, const std::string& key,
    const std::function<const nlohmann::json*(const nlohmann::json&)>& at = nullptr);
py::object ContactPairs(
    const nlohmann::json& contacts, const std::string& key,
    const std::function<const nlohmann::json*(const nlohmann::json&)>& at = nullptr);

// One field of a result class: its name and docstring.
struct FieldDoc {
  std::string name;
  std::string doc;
};

// Binds the class `name` (module-local) whose attributes are `fields`, with to_dict() and a repr
// of app::Summary; `doc` is the class's docstring.
void BindRecordResult(py::module_& m, const char* name, const std::string& doc,
                      const std::vector<FieldDoc>& fields);

// A command's episodes as Python results: with `episodes` 0 the episode `seed` on `threads`
// threads, else the list of episodes seed .. seed + episodes - 1, each on one thread, spread over
// `threads` (RunInterruptible: Ctrl-C stops at the next episode). `run` is called with the GIL
// released; `make` turns a record into a result, with the GIL held.
py::object RunRecords(long episodes, std::uint64_t seed, int threads,
                      const std::function<nlohmann::json(std::uint64_t seed, int threads)>& run,
                      const std::function<RecordResult(nlohmann::json)>& make);

// A file argument: a str, an os.PathLike (os.fspath), or a trigrasp.Mesh loaded from a file (its
// path). TypeError "FUNCTION(): NAME must be a str, os.PathLike or trigrasp.Mesh, got T";
// InputError "NAME: ..." for a Mesh built from arrays, which has no file.
std::string FileArgument(const py::handle& value, const std::string& name,
                         const std::string& function);

// The mesh file of a function that reads it as the command does (FileArgument of the parameter
// `name`), and how to read it: a trigrasp.Mesh gives its file and its load_options, and then the
// call may not give units, strict or fill_holes too (InputError "units: ..."); a path keeps the
// call's options.
std::string MeshFileArgument(const Call& call, const std::string& name, const std::string& function,
                             app::MeshInputOptions* options);

}  // namespace trigrasp::python
