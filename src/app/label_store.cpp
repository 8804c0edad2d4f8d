#include "app/label_store.h"

#include <hdf5.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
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

// A variable-length UTF-8 string type: h5py reads it as str.
hid_t Utf8Type() {
  const hid_t type = H5Tcopy(H5T_C_S1);
  if (type >= 0) {
    H5Tset_size(type, H5T_VARIABLE);
    H5Tset_cset(type, H5T_CSET_UTF8);
  }
  return type;
}

void StringAttribute(hid_t object, const std::string& name, const std::string& value) {
  Handle type(Utf8Type(), H5Tclose, "make a string type");
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "make a scalar space");
  Handle attribute(H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose, "create attribute " + name);
  const char* text = value.c_str();
  Check(H5Awrite(attribute, type, &text), "write attribute " + name);
}

template <typename T>
void ScalarAttribute(hid_t object, const std::string& name, hid_t file_type, hid_t memory_type,
                     T value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "make a scalar space");
  Handle attribute(H5Acreate2(object, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose, "create attribute " + name);
  Check(H5Awrite(attribute, memory_type, &value), "write attribute " + name);
}

void DoubleAttribute(hid_t object, const std::string& name, double value) {
  ScalarAttribute(object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, value);
}
void IntAttribute(hid_t object, const std::string& name, std::int64_t value) {
  ScalarAttribute(object, name, H5T_STD_I64LE, H5T_NATIVE_INT64, value);
}
void BoolAttribute(hid_t object, const std::string& name, bool value) {
  ScalarAttribute(object, name, H5T_STD_U8LE, H5T_NATIVE_UINT8,
                  static_cast<std::uint8_t>(value ? 1 : 0));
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

void Doubles(hid_t group, const std::string& name, const std::vector<hsize_t>& dims,
             const std::vector<double>& data) {
  Dataset(group, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, dims, data);
}
void Bytes(hid_t group, const std::string& name, const std::vector<hsize_t>& dims,
           const std::vector<std::uint8_t>& data) {
  Dataset(group, name, H5T_STD_U8LE, H5T_NATIVE_UINT8, dims, data);
}

// The numbers of a JSON array of numbers (nested: row by row) and its shape, or false.
bool NumericArray(const nlohmann::json& a, std::vector<hsize_t>* dims, std::vector<double>* out) {
  if (!a.is_array() || a.empty()) return false;
  if (a[0].is_array()) {
    std::vector<hsize_t> inner;
    for (const auto& row : a) {
      std::vector<hsize_t> d;
      if (!NumericArray(row, &d, out)) return false;
      if (!inner.empty() && d != inner) return false;
      inner = d;
    }
    dims->push_back(a.size());
    dims->insert(dims->end(), inner.begin(), inner.end());
    return true;
  }
  for (const auto& v : a) {
    if (!v.is_number() && !v.is_null()) return false;
    out->push_back(v.is_number() ? v.get<double>() : kNaN);
  }
  dims->push_back(a.size());
  return true;
}

// A JSON object's fields as attributes of `group` (integers int64, other numbers float64, null
// NaN, booleans uint8, strings UTF-8), nested objects' fields under their names joined by '_',
// and arrays of numbers as float64 datasets. Other arrays (of objects) are left out.
void WriteFlat(hid_t group, const std::string& prefix, const nlohmann::json& j) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string name = prefix + it.key();
    const nlohmann::json& v = it.value();
    if (v.is_object()) {
      WriteFlat(group, name + "_", v);
    } else if (v.is_boolean()) {
      BoolAttribute(group, name, v.get<bool>());
    } else if (v.is_number_integer()) {
      IntAttribute(group, name, v.get<std::int64_t>());
    } else if (v.is_number()) {
      DoubleAttribute(group, name, v.get<double>());
    } else if (v.is_null()) {
      DoubleAttribute(group, name, kNaN);
    } else if (v.is_string()) {
      StringAttribute(group, name, v.get<std::string>());
    } else if (v.is_array()) {
      std::vector<hsize_t> dims;
      std::vector<double> data;
      if (NumericArray(v, &dims, &data)) {
        Doubles(group, name, dims, data);
      } else if (v.empty()) {
        Doubles(group, name, {0}, {});
      }
    }
  }
}

hid_t MakeGroup(hid_t parent, const char* name) {
  const hid_t creation = TimelessCreation(H5P_GROUP_CREATE);
  const hid_t g = H5Gcreate2(parent, name, H5P_DEFAULT, creation, H5P_DEFAULT);
  if (creation >= 0) H5Pclose(creation);
  return g;
}

void WriteFile(const std::string& path, const ObjectLabels& labels) {
  Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
              "create " + path);
  StringAttribute(file, "format", "trigrasp-labels");
  IntAttribute(file, "format_version", kLabelsFormatVersion);
  StringAttribute(file, "run_key", KeyHash(labels.key));
  {
    Handle index(MakeGroup(file, "index"), H5Gclose, "create group index");
    WriteFlat(index, "", labels.index);
  }
  {
    Handle settings(MakeGroup(file, "settings"), H5Gclose, "create group settings");
    WriteFlat(settings, "", labels.settings);
  }
  {
    Handle object(MakeGroup(file, "object"), H5Gclose, "create group object");
    StringAttribute(object, "file", labels.file);
    StringAttribute(object, "label_root", labels.label_root);
    StringAttribute(object, "mesh_hash", labels.mesh_hash);
    // The loader's record of the units and the scale it read the file with (the unit's times the
    // manifest's) is the one written, once.
    nlohmann::json info = labels.info.is_object() ? labels.info : nlohmann::json::object();
    DoubleAttribute(object, "scale", info.value("scale", labels.scale));
    StringAttribute(object, "units", info.value("units", labels.units));
    info.erase("scale");
    info.erase("units");
    if (labels.info.is_object()) WriteFlat(object, "", info);
  }
  Handle grasps(MakeGroup(file, "grasps"), H5Gclose, "create group grasps");
  const ObjectGraspLabels& l = labels.labels;
  StringAttribute(grasps, "planner", labels.planner);
  StringAttribute(grasps, "contact", labels.contact);
  IntAttribute(grasps, "candidates", l.candidates);
  IntAttribute(grasps, "duplicates", l.duplicates);
  IntAttribute(grasps, "planner_episodes", l.planner_episodes);
  IntAttribute(grasps, "evaluations", l.evaluations);
  StringAttribute(grasps, "termination", l.termination);
  DoubleAttribute(grasps, "min_distance", l.min_distance);
  DoubleAttribute(grasps, "distance_scale", l.distance_scale);
  DoubleAttribute(grasps, "negatives", labels.negatives);
  IntAttribute(grasps, "robust_samples", labels.robust_samples);
  const hsize_t N = l.grasps.size(), n = static_cast<hsize_t>(l.contacts);
  std::vector<double> points, normals, bary, q, q_soft, min_mu, pfc, q_mean, q_p05;
  std::vector<double> transforms, width, approach;
  std::vector<std::int64_t> faces;
  std::vector<std::uint8_t> closure, positive, source, collision_free, held;
  std::vector<double> q_sim;
  const bool simulated = !l.grasps.empty() && l.grasps.front().simulated;
  const bool jaw = labels.planner == "plan-jaw";
  for (const GraspLabel& g : l.grasps) {
    for (hsize_t i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) points.push_back(g.contacts[i].p[k]);
      for (int k = 0; k < 3; ++k) normals.push_back(g.contacts[i].n_out[k]);
      faces.push_back(g.locations[i].face);
      bary.push_back(g.locations[i].alpha1);
      bary.push_back(g.locations[i].alpha2);
    }
    q.push_back(g.q);
    q_soft.push_back(g.q_soft);
    closure.push_back(g.force_closure ? 1 : 0);
    min_mu.push_back(g.min_mu);
    pfc.push_back(g.pfc);
    q_mean.push_back(g.q_mean);
    q_p05.push_back(g.q_p05);
    positive.push_back(g.positive ? 1 : 0);
    source.push_back(static_cast<std::uint8_t>(g.source));
    held.push_back(g.held ? 1 : 0);
    q_sim.push_back(g.q_sim);
    if (jaw) {
      for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) transforms.push_back(g.pose.pose(r, c));
      }
      width.push_back(g.pose.width);
      for (int k = 0; k < 3; ++k) approach.push_back(g.pose.approach[k]);
      collision_free.push_back(g.collision_free ? 1 : 0);
    }
  }
  Doubles(grasps, "contacts", {N, n, 3}, points);
  Doubles(grasps, "normals", {N, n, 3}, normals);
  Dataset(grasps, "contacts_face", H5T_STD_I64LE, H5T_NATIVE_INT64, {N, n}, faces);
  Doubles(grasps, "contacts_bary", {N, n, 2}, bary);
  Doubles(grasps, "q", {N}, q);
  Doubles(grasps, "q_soft", {N}, q_soft);
  Bytes(grasps, "force_closure", {N}, closure);
  Doubles(grasps, "min_mu", {N}, min_mu);
  Doubles(grasps, "pfc", {N}, pfc);
  Doubles(grasps, "q_mean", {N}, q_mean);
  Doubles(grasps, "q_p05", {N}, q_p05);
  Bytes(grasps, "positive", {N}, positive);
  Bytes(grasps, "source", {N}, source);
  if (simulated) {
    Bytes(grasps, "held", {N}, held);
    Doubles(grasps, "q_sim", {N}, q_sim);
  }
  if (jaw) {
    Doubles(grasps, "transforms", {N, 4, 4}, transforms);
    Doubles(grasps, "width", {N}, width);
    Doubles(grasps, "approach", {N, 3}, approach);
    Bytes(grasps, "collision_free", {N}, collision_free);
  }
}

// The attributes of a group as a JSON object (what WriteFlat wrote of a flat object).
struct AttributeReader {
  nlohmann::json out = nlohmann::json::object();
  bool ok = true;
};

herr_t ReadAttribute(hid_t location, const char* name, const H5A_info_t*, void* data) {
  auto* reader = static_cast<AttributeReader*>(data);
  const hid_t attribute = H5Aopen(location, name, H5P_DEFAULT);
  if (attribute < 0) return reader->ok = false, -1;
  const hid_t type = H5Aget_type(attribute);
  const H5T_class_t cls = H5Tget_class(type);
  if (cls == H5T_STRING && H5Tis_variable_str(type) > 0) {
    const hid_t memory = Utf8Type();
    char* text = nullptr;
    if (H5Aread(attribute, memory, &text) >= 0 && text != nullptr) {
      reader->out[name] = std::string(text);
      H5free_memory(text);
    } else {
      reader->ok = false;
    }
    H5Tclose(memory);
  } else if (cls == H5T_INTEGER) {
    std::int64_t value = 0;
    if (H5Aread(attribute, H5T_NATIVE_INT64, &value) >= 0) {
      reader->out[name] = value;
    } else {
      reader->ok = false;
    }
  } else if (cls == H5T_FLOAT) {
    double value = 0;
    if (H5Aread(attribute, H5T_NATIVE_DOUBLE, &value) >= 0) {
      reader->out[name] = value;
    } else {
      reader->ok = false;
    }
  }
  H5Tclose(type);
  H5Aclose(attribute);
  return 0;
}

// Dataset `name` of `group` as doubles (or bytes), with its shape; false when it is absent or not
// numeric.
template <typename T>
bool ReadDataset(hid_t group, const char* name, hid_t memory_type, std::vector<hsize_t>* dims,
                 std::vector<T>* out) {
  if (H5Lexists(group, name, H5P_DEFAULT) <= 0) return false;
  const hid_t set = H5Dopen2(group, name, H5P_DEFAULT);
  if (set < 0) return false;
  bool ok = false;
  const hid_t type = H5Dget_type(set);
  const hid_t space = H5Dget_space(set);
  const H5T_class_t cls = type >= 0 ? H5Tget_class(type) : H5T_NO_CLASS;
  const int rank = space >= 0 ? H5Sget_simple_extent_ndims(space) : -1;
  if ((cls == H5T_FLOAT || cls == H5T_INTEGER) && rank >= 0) {
    dims->assign(static_cast<std::size_t>(rank), 0);
    H5Sget_simple_extent_dims(space, dims->data(), nullptr);
    hsize_t count = 1;
    for (const hsize_t d : *dims) count *= d;
    out->assign(count, T{});
    ok = count == 0 || H5Dread(set, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out->data()) >= 0;
  }
  if (space >= 0) H5Sclose(space);
  if (type >= 0) H5Tclose(type);
  H5Dclose(set);
  return ok;
}

std::string ShapeText(const std::vector<hsize_t>& dims) {
  std::string text = "(";
  for (std::size_t i = 0; i < dims.size(); ++i) {
    text += (i ? ", " : "") + std::to_string(dims[i]);
  }
  return text + (dims.size() == 1 ? ",)" : ")");
}

// The attributes of `name` under `file` (a group), or of the file itself for "/".
nlohmann::json GroupAttributes(hid_t file, const char* name) {
  AttributeReader reader;
  if (std::string(name) == "/") {
    H5Aiterate2(file, H5_INDEX_NAME, H5_ITER_INC, nullptr, ReadAttribute, &reader);
  } else if (H5Lexists(file, name, H5P_DEFAULT) > 0) {
    const hid_t group = H5Gopen2(file, name, H5P_DEFAULT);
    if (group >= 0) {
      H5Aiterate2(group, H5_INDEX_NAME, H5_ITER_INC, nullptr, ReadAttribute, &reader);
      H5Gclose(group);
    }
  }
  return reader.out;
}

}  // namespace

bool IsHdf5File(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  return H5Fis_hdf5(path.c_str()) > 0;
}

LabelFile ReadLabelFile(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (H5Fis_hdf5(path.c_str()) <= 0) throw InputError(path + ": not an HDF5 file");
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open " + path);
  const nlohmann::json root = GroupAttributes(file, "/");
  if (root.value("format", "") != "trigrasp-labels") {
    throw InputError(path +
                     ": an HDF5 file but not a trigrasp labels file (no format attribute "
                     "\"trigrasp-labels\")");
  }
  const nlohmann::json version = root.value("format_version", nlohmann::json());
  if (version != nlohmann::json(kLabelsFormatVersion)) {
    throw InputError(path + ": a trigrasp labels file of format version " + version.dump() +
                     " (this trigrasp reads version " + std::to_string(kLabelsFormatVersion) + ")");
  }
  LabelFile out;
  const nlohmann::json object = GroupAttributes(file, "object");
  const nlohmann::json grasps = GroupAttributes(file, "grasps");
  out.settings = GroupAttributes(file, "settings");
  const nlohmann::json index = GroupAttributes(file, "index");
  out.status = index.value("status", "");
  out.error = index.value("error", "");
  auto text = [&](const nlohmann::json& group, const char* group_name, const char* key) {
    if (!group.contains(key) || !group[key].is_string()) {
      throw InputError(path + ": /" + group_name + " has no attribute " + key);
    }
    return group[key].get<std::string>();
  };
  out.file = text(object, "object", "file");
  out.label_root = text(object, "object", "label_root");
  out.units = text(object, "object", "units");
  out.mesh_hash = text(object, "object", "mesh_hash");
  if (!object.contains("scale") || !object["scale"].is_number()) {
    throw InputError(path + ": /object has no attribute scale");
  }
  out.scale = object["scale"].get<double>();
  out.planner = text(grasps, "grasps", "planner");
  out.contact = text(grasps, "grasps", "contact");
  out.robust_samples = grasps.value("robust_samples", 0L);

  const bool jaw = out.planner == "plan-jaw";
  Handle group(H5Gopen2(file, "grasps", H5P_DEFAULT), H5Gclose, "open /grasps of " + path);
  std::vector<hsize_t> dims;
  if (!ReadDataset(group, "contacts", H5T_NATIVE_DOUBLE, &dims, &out.points) || dims.size() != 3 ||
      dims[2] != 3) {
    throw InputError(path + ": /grasps/contacts is missing or not (N, n, 3)");
  }
  out.grasps = static_cast<long>(dims[0]);
  out.contacts = static_cast<long>(dims[1]);
  const hsize_t N = dims[0], n = dims[1];
  auto doubles = [&](const char* name, const std::vector<hsize_t>& shape, std::vector<double>* v) {
    std::vector<hsize_t> d;
    if (!ReadDataset(group, name, H5T_NATIVE_DOUBLE, &d, v) || d != shape) {
      throw InputError(path + ": /grasps/" + name + " is missing or not " + ShapeText(shape));
    }
  };
  auto bytes = [&](const char* name, std::vector<std::uint8_t>* v) {
    std::vector<hsize_t> d;
    if (!ReadDataset(group, name, H5T_NATIVE_UINT8, &d, v) || d != std::vector<hsize_t>{N}) {
      throw InputError(path + ": /grasps/" + name + " is missing or not " + ShapeText({N}));
    }
  };
  doubles("normals", {N, n, 3}, &out.normals);
  doubles("q", {N}, &out.q);
  doubles("q_soft", {N}, &out.q_soft);
  doubles("pfc", {N}, &out.pfc);
  doubles("min_mu", {N}, &out.min_mu);
  bytes("positive", &out.positive);
  bytes("force_closure", &out.force_closure);
  if (jaw) {
    doubles("transforms", {N, 4, 4}, &out.transforms);
    doubles("width", {N}, &out.width);
    bytes("collision_free", &out.collision_free);
  }
  return out;
}

std::string KeyHash(const std::string& key) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : key) h = (h ^ c) * 1099511628211ull;
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(h));
  return buffer;
}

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
  AttributeReader root, index;
  H5Aiterate2(file, H5_INDEX_NAME, H5_ITER_INC, nullptr, ReadAttribute, &root);
  if (root.ok && root.out.value("format", "") == "trigrasp-labels" &&
      root.out.value("format_version", 0) == kLabelsFormatVersion && root.out.contains("run_key") &&
      H5Lexists(file, "index", H5P_DEFAULT) > 0) {
    const hid_t group = H5Gopen2(file, "index", H5P_DEFAULT);
    if (group >= 0) {
      H5Aiterate2(group, H5_INDEX_NAME, H5_ITER_INC, nullptr, ReadAttribute, &index);
      H5Gclose(group);
      if (index.ok) head = LabelsHead{root.out["run_key"].get<std::string>(), index.out};
    }
  }
  H5Fclose(file);
  return head;
}

}  // namespace trigrasp::app
