// Long on purpose (about 480 lines): the one wrapper of the HDF5 C API (files, datasets of every
// element type, chunking, attributes), which the rest of the code reaches only through it.
#include "common/io/hdf5_file.h"

#include <fmt/format.h>

#include <functional>
#include <numeric>
#include <utility>

#include "common/core/errors.h"

namespace lwir::io {
namespace {

// Closes an HDF5 identifier when it leaves scope.
class ScopedId {
 public:
  ScopedId(hid_t id, herr_t (*closer)(hid_t)) : id_(id), closer_(closer) {}
  ~ScopedId() {
    if (id_ >= 0) closer_(id_);
  }
  ScopedId(const ScopedId&) = delete;
  ScopedId& operator=(const ScopedId&) = delete;
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*closer_)(hid_t);
};

// No library shutdown at exit: after a failed write (a full disk) H5Fclose fails and leaves the
// file in the library's table, and HDF5's atexit handler then crashes closing it again. Every
// file is closed by its Hdf5File; the temporaries of failed writes are removed by AtomicFile.
// Must run before the library initialises, hence a static initialiser.
const bool hdf5_shutdown_at_exit_disabled = H5dont_atexit() >= 0;

// The text of the system error (errno) that the current HDF5 error stack records, e.g. "No
// space left on device", or "" when the failure was not a system call's.
std::string system_error_on_hdf5_stack() {
  std::string text;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_DOWNWARD,
      [](unsigned, const H5E_error2_t* error, void* found) -> herr_t {
        auto& out = *static_cast<std::string*>(found);
        const std::string description = error->desc ? error->desc : "";
        const std::string marker = "error message = '";
        const auto start = description.find(marker);
        if (out.empty() && start != std::string::npos) {
          const auto end = description.find('\'', start + marker.size());
          out = description.substr(start + marker.size(), end - start - marker.size());
        }
        return 0;
      },
      &text);
  return text;
}

// The library prints its own error stack by default; we report our own messages instead. The
// setting is per thread in a thread-safe HDF5 (Debian's), so each thread that opens a file sets
// it: a column-cache write from a worker thread printed a raw HDF5-DIAG dump (issue 25).
void silence_hdf5_errors() {
  (void)hdf5_shutdown_at_exit_disabled;
  static thread_local const bool silenced = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)silenced;
}

std::vector<hsize_t> to_hsize(const Shape& shape) {
  return {shape.begin(), shape.end()};
}

std::uint64_t element_count(const Shape& shape) {
  return std::accumulate(shape.begin(), shape.end(), std::uint64_t{1}, std::multiplies<>());
}

hid_t string_type() {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  return type;
}

}  // namespace

template <>
hid_t native_type<std::uint8_t>() {
  return H5T_NATIVE_UINT8;
}
template <>
hid_t native_type<std::int32_t>() {
  return H5T_NATIVE_INT32;
}
template <>
hid_t native_type<std::int64_t>() {
  return H5T_NATIVE_INT64;
}
template <>
hid_t native_type<std::uint64_t>() {
  return H5T_NATIVE_UINT64;
}
template <>
hid_t native_type<float>() {
  return H5T_NATIVE_FLOAT;
}
template <>
hid_t native_type<double>() {
  return H5T_NATIVE_DOUBLE;
}
template <>
const char* type_name<std::uint8_t>() {
  return "uint8";
}
template <>
const char* type_name<std::int32_t>() {
  return "int32";
}
template <>
const char* type_name<std::int64_t>() {
  return "int64";
}
template <>
const char* type_name<std::uint64_t>() {
  return "uint64";
}
template <>
const char* type_name<float>() {
  return "float32";
}
template <>
const char* type_name<double>() {
  return "float64";
}

Hdf5File Hdf5File::create(const std::string& path) {
  silence_hdf5_errors();
  const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (id < 0) {
    const std::string system_error = system_error_on_hdf5_stack();
    throw RuntimeError(path + ": cannot create HDF5 file" +
                       (system_error.empty() ? "" : ": " + system_error));
  }
  return Hdf5File(id, path);
}

Hdf5File Hdf5File::open_read_only(const std::string& path) {
  silence_hdf5_errors();
  if (H5Fis_hdf5(path.c_str()) <= 0) throw RuntimeError(path + ": missing or not an HDF5 file");
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw RuntimeError(path + ": cannot open HDF5 file");
  return Hdf5File(id, path);
}

Hdf5File::~Hdf5File() {
  if (id_ >= 0) H5Fclose(id_);  // failures were reported by close() or are being unwound
}

Hdf5File::Hdf5File(Hdf5File&& other) noexcept : id_(other.id_), path_(std::move(other.path_)) {
  other.id_ = -1;
}

Hdf5File& Hdf5File::operator=(Hdf5File&& other) noexcept {
  if (this != &other) {
    if (id_ >= 0) H5Fclose(id_);
    id_ = other.id_;
    path_ = std::move(other.path_);
    other.id_ = -1;
  }
  return *this;
}

void Hdf5File::close() {
  if (id_ < 0) return;
  const hid_t id = std::exchange(id_, -1);
  // Closing writes the metadata still cached: on a full disk this is where a write fails.
  if (H5Fclose(id) < 0) {
    const std::string system_error = system_error_on_hdf5_stack();
    throw RuntimeError(fmt::format("{}: cannot close the HDF5 file{}", path_,
                                   system_error.empty() ? "" : ": " + system_error));
  }
}

void Hdf5File::flush() {
  if (H5Fflush(id_, H5F_SCOPE_GLOBAL) < 0) fail("/", "flush failed");
}

void Hdf5File::fail(const std::string& object, const std::string& what) const {
  const std::string system_error = system_error_on_hdf5_stack();
  throw RuntimeError(system_error.empty()
                         ? fmt::format("{}: {}: {}", path_, object, what)
                         : fmt::format("{}: {}: {}: {}", path_, object, what, system_error));
}

bool Hdf5File::exists(const std::string& object) const {
  // Check each path component so that a missing parent is "absent", not an HDF5 error.
  std::string prefix;
  std::size_t start = 0;
  while (start < object.size()) {
    std::size_t end = object.find('/', start);
    if (end == std::string::npos) end = object.size();
    if (end > start) {
      prefix.push_back('/');
      prefix.append(object, start, end - start);
      if (H5Lexists(id_, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    }
    start = end + 1;
  }
  return true;
}

void Hdf5File::create_group(const std::string& group) {
  const ScopedId id(H5Gcreate2(id_, group.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                    H5Gclose);
  if (!id.valid()) fail(group, "cannot create group");
}

template <class T>
void Hdf5File::write(const std::string& dataset, const T* data, const Shape& shape,
                     const DatasetOptions& options) {
  const auto dims = to_hsize(shape);
  const ScopedId space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                       H5Sclose);
  const ScopedId properties(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (!options.chunk.empty()) {
    if (options.chunk.size() != shape.size()) fail(dataset, "chunk rank differs from data rank");
    auto chunk = to_hsize(options.chunk);
    for (std::size_t i = 0; i < chunk.size(); ++i)
      chunk[i] = std::max<hsize_t>(1, std::min(chunk[i], dims[i]));
    H5Pset_chunk(properties.get(), static_cast<int>(chunk.size()), chunk.data());
    if (options.deflate_level > 0) {
      H5Pset_shuffle(properties.get());
      H5Pset_deflate(properties.get(), static_cast<unsigned>(options.deflate_level));
    }
  } else if (options.deflate_level > 0) {
    fail(dataset, "compression needs a chunk shape");
  }
  const ScopedId link_properties(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(link_properties.get(), 1);
  const ScopedId id(H5Dcreate2(id_, dataset.c_str(), native_type<T>(), space.get(),
                               link_properties.get(), properties.get(), H5P_DEFAULT),
                    H5Dclose);
  if (!id.valid()) fail(dataset, "cannot create dataset");
  if (element_count(shape) > 0 &&
      H5Dwrite(id.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail(dataset, "write failed");
}

Shape Hdf5File::shape(const std::string& dataset) const {
  const ScopedId id(H5Dopen2(id_, dataset.c_str(), H5P_DEFAULT), H5Dclose);
  if (!id.valid()) fail(dataset, "no such dataset");
  const ScopedId space(H5Dget_space(id.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return {dims.begin(), dims.end()};
}

namespace {
const char* stored_type_name(hid_t type) {
  if (H5Tequal(type, H5T_NATIVE_UINT8) > 0) return "uint8";
  if (H5Tequal(type, H5T_NATIVE_INT32) > 0) return "int32";
  if (H5Tequal(type, H5T_NATIVE_INT64) > 0) return "int64";
  if (H5Tequal(type, H5T_NATIVE_UINT64) > 0) return "uint64";
  if (H5Tequal(type, H5T_NATIVE_FLOAT) > 0) return "float32";
  if (H5Tequal(type, H5T_NATIVE_DOUBLE) > 0) return "float64";
  return "unsupported";
}
}  // namespace

std::string Hdf5File::element_type_name(const std::string& dataset) const {
  const ScopedId id(H5Dopen2(id_, dataset.c_str(), H5P_DEFAULT), H5Dclose);
  if (!id.valid()) fail(dataset, "no such dataset");
  const ScopedId stored(H5Dget_type(id.get()), H5Tclose);
  const ScopedId native(H5Tget_native_type(stored.get(), H5T_DIR_ASCEND), H5Tclose);
  return stored_type_name(native.get());
}

template <class T>
Array<T> Hdf5File::read(const std::string& dataset) const {
  const std::string stored = element_type_name(dataset);
  if (stored != type_name<T>())
    fail(dataset, fmt::format("element type is {}, expected {}", stored, type_name<T>()));
  Array<T> array;
  array.shape = shape(dataset);
  array.data.resize(element_count(array.shape));
  const ScopedId id(H5Dopen2(id_, dataset.c_str(), H5P_DEFAULT), H5Dclose);
  if (!array.data.empty() &&
      H5Dread(id.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, array.data.data()) < 0)
    fail(dataset, "read failed (corrupt file?)");
  return array;
}

Array<float> Hdf5File::read_as_float(const std::string& dataset) const {
  const ScopedId id(H5Dopen2(id_, dataset.c_str(), H5P_DEFAULT), H5Dclose);
  if (!id.valid()) fail(dataset, "no such dataset");
  const ScopedId stored(H5Dget_type(id.get()), H5Tclose);
  const H5T_class_t type_class = H5Tget_class(stored.get());
  if (type_class != H5T_INTEGER && type_class != H5T_FLOAT) fail(dataset, "is not numeric");
  Array<float> array;
  array.shape = shape(dataset);
  array.data.resize(element_count(array.shape));
  if (!array.data.empty() &&
      H5Dread(id.get(), H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, array.data.data()) < 0)
    fail(dataset, "read failed (corrupt file?)");
  return array;
}

std::vector<unsigned char> Hdf5File::read_bytes(const std::string& dataset) const {
  const std::string stored = element_type_name(dataset);
  const ScopedId id(H5Dopen2(id_, dataset.c_str(), H5P_DEFAULT), H5Dclose);
  const ScopedId type(H5Dget_type(id.get()), H5Tclose);
  const ScopedId native(H5Tget_native_type(type.get(), H5T_DIR_ASCEND), H5Tclose);
  if (stored == std::string("unsupported")) fail(dataset, "unsupported element type");
  const std::size_t element_size = H5Tget_size(native.get());
  std::vector<unsigned char> bytes(element_count(shape(dataset)) * element_size);
  if (!bytes.empty() &&
      H5Dread(id.get(), native.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()) < 0)
    fail(dataset, "read failed (corrupt file?)");
  return bytes;
}

std::vector<std::string> Hdf5File::dataset_names() const {
  std::vector<std::string> names;
  struct Visitor {
    static herr_t visit(hid_t, const char* name, const H5O_info_t* info, void* data) {
      if (info->type == H5O_TYPE_DATASET)
        static_cast<std::vector<std::string>*>(data)->push_back(std::string("/") + name);
      return 0;
    }
  };
  if (H5Ovisit2(id_, H5_INDEX_NAME, H5_ITER_INC, &Visitor::visit, &names, H5O_INFO_BASIC) < 0)
    fail("/", "cannot list datasets");
  return names;
}

namespace {
// Opens the object an attribute hangs on (root, group or dataset).
hid_t open_object(hid_t file, const std::string& object) {
  return H5Oopen(file, object.c_str(), H5P_DEFAULT);
}
}  // namespace

void Hdf5File::set_attribute(const std::string& object, const std::string& name,
                             const std::string& value) {
  const ScopedId target(open_object(id_, object), H5Oclose);
  if (!target.valid()) fail(object, "no such object for attribute " + name);
  if (H5Aexists(target.get(), name.c_str()) > 0) H5Adelete(target.get(), name.c_str());
  const ScopedId type(string_type(), H5Tclose);
  const ScopedId space(H5Screate(H5S_SCALAR), H5Sclose);
  const ScopedId attribute(
      H5Acreate2(target.get(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
      H5Aclose);
  const char* text = value.c_str();
  if (!attribute.valid() || H5Awrite(attribute.get(), type.get(), &text) < 0)
    fail(object, "cannot write attribute " + name);
}

namespace {
template <class T>
void write_numeric_attribute(hid_t file, const std::string& object, const std::string& name,
                             const T* values, hsize_t count, bool scalar,
                             const std::function<void(const std::string&)>& fail) {
  const ScopedId target(open_object(file, object), H5Oclose);
  if (!target.valid()) fail("no such object for attribute " + name);
  if (H5Aexists(target.get(), name.c_str()) > 0) H5Adelete(target.get(), name.c_str());
  const ScopedId space(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &count, nullptr),
                       H5Sclose);
  const ScopedId attribute(H5Acreate2(target.get(), name.c_str(), native_type<T>(), space.get(),
                                      H5P_DEFAULT, H5P_DEFAULT),
                           H5Aclose);
  if (!attribute.valid() || H5Awrite(attribute.get(), native_type<T>(), values) < 0)
    fail("cannot write attribute " + name);
}
}  // namespace

void Hdf5File::set_attribute(const std::string& object, const std::string& name,
                             std::int64_t value) {
  write_numeric_attribute<std::int64_t>(id_, object, name, &value, 1, true,
                                        [&](const std::string& what) { fail(object, what); });
}

void Hdf5File::set_attribute(const std::string& object, const std::string& name, double value) {
  write_numeric_attribute<double>(id_, object, name, &value, 1, true,
                                  [&](const std::string& what) { fail(object, what); });
}

void Hdf5File::set_attribute(const std::string& object, const std::string& name,
                             const std::vector<double>& value) {
  write_numeric_attribute<double>(id_, object, name, value.data(), value.size(), false,
                                  [&](const std::string& what) { fail(object, what); });
}

bool Hdf5File::has_attribute(const std::string& object, const std::string& name) const {
  const ScopedId target(open_object(id_, object), H5Oclose);
  return target.valid() && H5Aexists(target.get(), name.c_str()) > 0;
}

std::string Hdf5File::string_attribute(const std::string& object, const std::string& name) const {
  const ScopedId target(open_object(id_, object), H5Oclose);
  if (!target.valid() || H5Aexists(target.get(), name.c_str()) <= 0)
    fail(object, "missing attribute " + name);
  const ScopedId attribute(H5Aopen(target.get(), name.c_str(), H5P_DEFAULT), H5Aclose);
  const ScopedId stored(H5Aget_type(attribute.get()), H5Tclose);
  if (H5Tget_class(stored.get()) != H5T_STRING) fail(object, "attribute " + name + " is not text");
  if (H5Tis_variable_str(stored.get()) > 0) {
    const ScopedId type(string_type(), H5Tclose);
    char* text = nullptr;
    if (H5Aread(attribute.get(), type.get(), &text) < 0) fail(object, "cannot read " + name);
    std::string value = text ? text : "";
    const ScopedId space(H5Aget_space(attribute.get()), H5Sclose);
    H5Dvlen_reclaim(type.get(), space.get(), H5P_DEFAULT, &text);
    return value;
  }
  // Fixed-length strings, as some writers (e.g. h5py with numpy bytes) store them.
  const std::size_t size = H5Tget_size(stored.get());
  std::string value(size, '\0');
  if (H5Aread(attribute.get(), stored.get(), value.data()) < 0) fail(object, "cannot read " + name);
  value.resize(value.find('\0') == std::string::npos ? size : value.find('\0'));
  return value;
}

namespace {
template <class T>
std::vector<T> read_numeric_attribute(hid_t file, const std::string& object,
                                      const std::string& name,
                                      const std::function<void(const std::string&)>& fail) {
  const ScopedId target(open_object(file, object), H5Oclose);
  if (!target.valid() || H5Aexists(target.get(), name.c_str()) <= 0)
    fail("missing attribute " + name);
  const ScopedId attribute(H5Aopen(target.get(), name.c_str(), H5P_DEFAULT), H5Aclose);
  const ScopedId stored(H5Aget_type(attribute.get()), H5Tclose);
  const auto type_class = H5Tget_class(stored.get());
  if (type_class != H5T_INTEGER && type_class != H5T_FLOAT)
    fail("attribute " + name + " is not numeric");
  const ScopedId space(H5Aget_space(attribute.get()), H5Sclose);
  const hssize_t count = H5Sget_simple_extent_npoints(space.get());
  std::vector<T> values(static_cast<std::size_t>(std::max<hssize_t>(count, 0)));
  if (H5Aread(attribute.get(), native_type<T>(), values.data()) < 0)
    fail("cannot read attribute " + name);
  return values;
}
}  // namespace

std::int64_t Hdf5File::int_attribute(const std::string& object, const std::string& name) const {
  const auto values = read_numeric_attribute<std::int64_t>(
      id_, object, name, [&](const std::string& what) { fail(object, what); });
  if (values.size() != 1) fail(object, "attribute " + name + " is not a scalar");
  return values.front();
}

double Hdf5File::double_attribute(const std::string& object, const std::string& name) const {
  const auto values = read_numeric_attribute<double>(
      id_, object, name, [&](const std::string& what) { fail(object, what); });
  if (values.size() != 1) fail(object, "attribute " + name + " is not a scalar");
  return values.front();
}

std::vector<double> Hdf5File::double_array_attribute(const std::string& object,
                                                     const std::string& name) const {
  return read_numeric_attribute<double>(id_, object, name,
                                        [&](const std::string& what) { fail(object, what); });
}

std::string hdf5_version_string() {
  unsigned major = 0, minor = 0, release = 0;
  H5get_libversion(&major, &minor, &release);
  return fmt::format("{}.{}.{}", major, minor, release);
}

#define LWIR_INSTANTIATE_HDF5(T)                                               \
  template void Hdf5File::write<T>(const std::string&, const T*, const Shape&, \
                                   const DatasetOptions&);                     \
  template Array<T> Hdf5File::read<T>(const std::string&) const;
LWIR_INSTANTIATE_HDF5(std::uint8_t)
LWIR_INSTANTIATE_HDF5(std::int32_t)
LWIR_INSTANTIATE_HDF5(std::int64_t)
LWIR_INSTANTIATE_HDF5(std::uint64_t)
LWIR_INSTANTIATE_HDF5(float)
LWIR_INSTANTIATE_HDF5(double)
#undef LWIR_INSTANTIATE_HDF5

}  // namespace lwir::io
