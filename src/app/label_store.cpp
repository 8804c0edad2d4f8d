#include "app/label_store.h"

#include <hdf5.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "trigrasp/atomic_write.h"
#include "trigrasp/error.h"

namespace trigrasp::app {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// An HDF5 handle closed by its own close function.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what) : id_(id), close_(close) {
    if (id_ < 0) throw InputError("HDF5: cannot " + what);
  }
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  operator hid_t() const { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

void Check(herr_t status, const std::string& what) {
  if (status < 0) throw InputError("HDF5: cannot " + what);
}

// Properties that record no modification times (the same labels give the same bytes).
hid_t TimelessCreation(hid_t cls) {
  const hid_t p = H5Pcreate(cls);
  if (p >= 0) H5Pset_obj_track_times(p, 0);
  return p;
}

void StringAttribute(hid_t object, const std::string& name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "make a string type");
  Check(H5Tset_size(type, std::max<std::size_t>(1, value.size())), "size a string");
  Check(H5Tset_strpad(type, H5T_STR_NULLPAD), "pad a string");
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "make a scalar space");
  Handle attribute(H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose, "create attribute " + name);
  const std::string bytes = value.empty() ? std::string(1, '\0') : value;
  Check(H5Awrite(attribute, type, bytes.data()), "write attribute " + name);
}

std::optional<std::string> ReadStringAttribute(hid_t object, const std::string& name) {
  if (H5Aexists(object, name.c_str()) <= 0) return std::nullopt;
  const hid_t attribute = H5Aopen(object, name.c_str(), H5P_DEFAULT);
  if (attribute < 0) return std::nullopt;
  const hid_t type = H5Aget_type(attribute);
  std::optional<std::string> out;
  if (type >= 0 && H5Tget_class(type) == H5T_STRING && !H5Tis_variable_str(type)) {
    std::string value(H5Tget_size(type), '\0');
    if (H5Aread(attribute, type, value.data()) >= 0) {
      value.resize(value.find('\0') == std::string::npos ? value.size() : value.find('\0'));
      out = value;
    }
  }
  if (type >= 0) H5Tclose(type);
  H5Aclose(attribute);
  return out;
}

void DoubleAttribute(hid_t object, const std::string& name, double value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "make a scalar space");
  Handle attribute(
      H5Acreate2(object, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
      "create attribute " + name);
  Check(H5Awrite(attribute, H5T_NATIVE_DOUBLE, &value), "write attribute " + name);
}

template <typename T>
void Dataset(hid_t group, const std::string& name, hid_t file_type, hid_t memory_type,
             const std::vector<hsize_t>& dims, const std::vector<T>& data) {
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose,
               "make the space of " + name);
  Handle creation(TimelessCreation(H5P_DATASET_CREATE), H5Pclose, "make dataset properties");
  Handle set(H5Dcreate2(group, name.c_str(), file_type, space, H5P_DEFAULT, creation, H5P_DEFAULT),
             H5Dclose, "create dataset " + name);
  if (!data.empty())
    Check(H5Dwrite(set, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()),
          "write dataset " + name);
}

double NumberOr(const nlohmann::json& value, double fallback) {
  return value.is_number() ? value.get<double>() : fallback;
}

void WriteFile(const std::string& path, const ObjectLabels& labels) {
  Handle creation(TimelessCreation(H5P_GROUP_CREATE), H5Pclose, "make group properties");
  Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
              "create " + path);
  StringAttribute(file, "label", labels.key);
  StringAttribute(file, "index", labels.index.dump());
  {
    Handle object(H5Gcreate2(file, "object", H5P_DEFAULT, creation, H5P_DEFAULT), H5Gclose,
                  "create group object");
    StringAttribute(object, "file", labels.file);
    StringAttribute(object, "mesh_hash", labels.mesh_hash);
    DoubleAttribute(object, "scale", labels.scale);
    StringAttribute(object, "info", labels.info.dump());
  }
  Handle grasps(H5Gcreate2(file, "grasps", H5P_DEFAULT, creation, H5P_DEFAULT), H5Gclose,
                "create group grasps");
  StringAttribute(grasps, "planner", labels.planner);
  StringAttribute(grasps, "settings", labels.settings.dump());
  const hsize_t N = labels.records.size(), n = static_cast<hsize_t>(labels.contacts);
  std::vector<std::uint64_t> seeds;
  std::vector<double> q, seconds, bary, points, normals, min_mu, width, approach, pose;
  std::vector<std::uint8_t> closure;
  std::vector<std::int64_t> evaluations, faces;
  const bool jaw = labels.planner == "plan-jaw";
  for (const nlohmann::json& r : labels.records) {
    seeds.push_back(r.value("seed", std::uint64_t{0}));
    q.push_back(NumberOr(r.value("q", nlohmann::json()), kNaN));
    closure.push_back(r.value("force_closure", false) ? 1 : 0);
    evaluations.push_back(r.value("evaluations", 0L));
    seconds.push_back(r.value("seconds", kNaN));
    const nlohmann::json contacts = r.value("contacts", nlohmann::json::array());
    for (hsize_t i = 0; i < n; ++i) {
      const bool has = i < contacts.size();
      const nlohmann::json c = has ? contacts[i] : nlohmann::json::object();
      faces.push_back(has ? c.value("face", -1L) : -1);
      for (int k = 0; k < 2; ++k) bary.push_back(has ? NumberOr(c["bary"][k], kNaN) : kNaN);
      for (int k = 0; k < 3; ++k) points.push_back(has ? NumberOr(c["p"][k], kNaN) : kNaN);
      for (int k = 0; k < 3; ++k) normals.push_back(has ? NumberOr(c["n"][k], kNaN) : kNaN);
    }
    if (labels.min_mu) {
      const nlohmann::json mu = r.value("min_mu", nlohmann::json());
      min_mu.push_back(mu.is_number()     ? mu.get<double>()
                       : contacts.empty() ? kNaN
                                          : std::numeric_limits<double>::infinity());
    }
    if (jaw) {
      width.push_back(NumberOr(r.value("width", nlohmann::json()), kNaN));
      const nlohmann::json a = r.value("approach", nlohmann::json());
      for (int k = 0; k < 3; ++k) approach.push_back(a.is_array() ? NumberOr(a[k], kNaN) : kNaN);
      const nlohmann::json m = r.value("pose", nlohmann::json());
      for (int i = 0; i < 4; ++i) {
        for (int k = 0; k < 4; ++k) pose.push_back(m.is_array() ? NumberOr(m[i][k], kNaN) : kNaN);
      }
    }
  }
  const hid_t F64 = H5T_IEEE_F64LE, D = H5T_NATIVE_DOUBLE;
  Dataset(grasps, "seeds", H5T_STD_U64LE, H5T_NATIVE_UINT64, {N}, seeds);
  Dataset(grasps, "q", F64, D, {N}, q);
  Dataset(grasps, "force_closure", H5T_STD_U8LE, H5T_NATIVE_UINT8, {N}, closure);
  Dataset(grasps, "evaluations", H5T_STD_I64LE, H5T_NATIVE_INT64, {N}, evaluations);
  Dataset(grasps, "seconds", F64, D, {N}, seconds);
  Dataset(grasps, "contacts_face", H5T_STD_I64LE, H5T_NATIVE_INT64, {N, n}, faces);
  Dataset(grasps, "contacts_bary", F64, D, {N, n, 2}, bary);
  Dataset(grasps, "points", F64, D, {N, n, 3}, points);
  Dataset(grasps, "normals", F64, D, {N, n, 3}, normals);
  if (labels.min_mu) Dataset(grasps, "min_mu", F64, D, {N}, min_mu);
  if (jaw) {
    Dataset(grasps, "width", F64, D, {N}, width);
    Dataset(grasps, "approach", F64, D, {N, 3}, approach);
    Dataset(grasps, "pose", F64, D, {N, 4, 4}, pose);
  }
}

}  // namespace

void WriteObjectLabels(const std::string& path, const ObjectLabels& labels) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are ours to say, in one line
  ReplaceFileAtomically(path, [&](const std::string& temporary) {
    try {
      WriteFile(temporary, labels);
    } catch (const InputError& e) {
      throw InputError(path + ": " + e.what());
    }
  });
}

std::optional<LabelsHead> ReadLabelsHead(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (H5Fis_hdf5(path.c_str()) <= 0) return std::nullopt;
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) return std::nullopt;
  std::optional<LabelsHead> head;
  const auto key = ReadStringAttribute(file, "label");
  const auto index = ReadStringAttribute(file, "index");
  if (key && index) {
    const nlohmann::json parsed = nlohmann::json::parse(*index, nullptr, false);
    if (!parsed.is_discarded()) head = LabelsHead{*key, parsed};
  }
  H5Fclose(file);
  return head;
}

}  // namespace trigrasp::app
