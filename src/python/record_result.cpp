#include "record_result.h"

#include <cmath>
#include <limits>
#include <utility>

#include "app/records.h"
#include "convert.h"
#include "trigrasp/error.h"

namespace trigrasp::python {

py::object ReadOnly(py::array a) {
  a.attr("setflags")(py::arg("write") = false);
  return std::move(a);
}

py::object FieldOf(const nlohmann::json& record, const std::string& key) {
  if (!record.contains(key)) return py::none();
  const nlohmann::json& v = record[key];
  if (v.is_boolean()) return py::bool_(v.get<bool>());
  if (v.is_number_unsigned()) return py::int_(v.get<std::uint64_t>());
  if (v.is_number_integer()) return py::int_(v.get<long long>());
  if (v.is_number()) return py::float_(v.get<double>());
  if (v.is_string()) return py::str(v.get<std::string>());
  return py::none();
}

namespace {

using Locate = std::function<const nlohmann::json*(const nlohmann::json&)>;

const nlohmann::json* Holder(const nlohmann::json& contact, const Locate& at) {
  return at ? at(contact) : &contact;
}

}  // namespace

py::object ContactPoints(const nlohmann::json& contacts, const std::string& key, const Locate& at) {
  std::vector<double> values;
  const auto n = static_cast<py::ssize_t>(contacts.size());
  for (const nlohmann::json& c : contacts) {
    const nlohmann::json* h = Holder(c, at);
    const bool has = h != nullptr && h->contains(key) && (*h)[key].is_array();
    for (int i = 0; i < 3; ++i) {
      values.push_back(has ? (*h)[key][i].get<double>() : std::nan(""));
    }
  }
  return ReadOnly(NewArray(values, {n, 3}));
}

py::object ContactIndices(const nlohmann::json& contacts, const std::string& key,
                          const Locate& at) {
  std::vector<std::int64_t> values;
  for (const nlohmann::json& c : contacts) {
    const nlohmann::json* h = Holder(c, at);
    const bool has = h != nullptr && h->contains(key) && (*h)[key].is_number_integer();
    values.push_back(has ? (*h)[key].get<std::int64_t>() : -1);
  }
  return ReadOnly(NewIndexArray(values, {static_cast<py::ssize_t>(values.size())}));
}

py::object ContactPairs(const nlohmann::json& contacts, const std::string& key, const Locate& at) {
  std::vector<double> values;
  for (const nlohmann::json& c : contacts) {
    const nlohmann::json* h = Holder(c, at);
    const bool has = h != nullptr && h->contains(key) && (*h)[key].is_array();
    for (int i = 0; i < 2; ++i) values.push_back(has ? (*h)[key][i].get<double>() : std::nan(""));
  }
  return ReadOnly(NewArray(values, {static_cast<py::ssize_t>(contacts.size()), 2}));
}

void BindRecordResult(py::module_& m, const char* name, const std::string& doc,
                      const std::vector<FieldDoc>& fields) {
  py::class_<RecordResult> cls(m, name, doc.c_str(), py::module_local());
  for (const FieldDoc& f : fields) {
    const std::string key = f.name;
    cls.def_property_readonly(
        f.name.c_str(),
        [key](const RecordResult& r) {
          const auto it = r.fields.find(key);
          return it == r.fields.end() ? py::object(py::none()) : it->second;
        },
        f.doc.c_str());
  }
  cls.def(
      "to_dict", [](const RecordResult& r) { return ToPython(r.record); },
      "to_dict() -> dict: the record exactly as the command writes it");
  const std::string type = std::string("<trigrasp.") + name + " ";
  cls.def("__repr__",
          [type](const RecordResult& r) { return type + app::Summary(r.record) + ">"; });
}

py::object RunRecords(long episodes, std::uint64_t seed, int threads,
                      const std::function<nlohmann::json(std::uint64_t, int)>& run,
                      const std::function<RecordResult(nlohmann::json)>& make) {
  if (episodes > 0) {
    std::vector<nlohmann::json> records(episodes);
    // As `--episodes`: the episodes spread over the threads, each planned on one.
    RunInterruptible(episodes, threads, 1,
                     [&](long i) { records[i] = run(seed + static_cast<std::uint64_t>(i), 1); });
    py::list list;
    for (nlohmann::json& r : records) list.append(py::cast(make(std::move(r))));
    return std::move(list);
  }
  nlohmann::json record;
  {
    py::gil_scoped_release release;
    record = run(seed, threads);
  }
  return py::cast(make(std::move(record)));
}

std::string FileArgument(const py::handle& value, const std::string& name,
                         const std::string& function) {
  py::object v = py::reinterpret_borrow<py::object>(value);
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::hasattr(v, "__fspath__")) {
    py::object path = py::module_::import("os").attr("fspath")(v);
    if (py::isinstance<py::str>(path)) return path.cast<std::string>();
  }
  const std::string type = py::str(py::type::handle_of(v).attr("__name__")).cast<std::string>();
  if (type == "Mesh" && py::hasattr(v, "path")) {
    const py::object path = v.attr("path");
    if (path.is_none()) {
      throw InputError(name + ": a Mesh built from arrays has no file; " + function +
                       "() reads the mesh file as the command does (give its path)");
    }
    return path.cast<std::string>();
  }
  throw py::type_error(function + "(): " + name +
                       " must be a str, os.PathLike or trigrasp.Mesh, got " + type);
}

std::string MeshFileArgument(const Call& call, const std::string& name, const std::string& function,
                             app::MeshInputOptions* options) {
  const py::object& value = call.parameters.at(name);
  const std::string path = FileArgument(value, name, function);
  if (!py::hasattr(value, "load_options")) return path;
  for (const char* key : {"units", "strict", "fill_holes"}) {
    if (call.options.count(key)) {
      throw InputError(std::string(key) + ": the Mesh was loaded with its own " + key +
                       "; give it to trigrasp.load(), or give " + function + "() the path");
    }
  }
  const py::dict loaded = value.attr("load_options");
  options->units = loaded["units"].cast<std::string>();
  options->strict = loaded["strict"].cast<bool>();
  options->fill_holes = loaded["fill_holes"].cast<bool>();
  return path;
}

}  // namespace trigrasp::python
