#pragma once
// A thin RAII layer over the HDF5 C API: typed n-D datasets (optionally chunked and deflated),
// string and numeric attributes, groups. Errors become RuntimeError naming file and object.
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace lwir::io {

using Shape = std::vector<std::uint64_t>;

struct DatasetOptions {
  Shape chunk;            // empty = contiguous storage
  int deflate_level = 0;  // 0 = no compression (requires chunks when > 0)
  // An artifact's floating-point dataset must be finite (ArtifactWriter refuses NaN and inf),
  // unless NaN is its documented "no value" (image scores of a flat scene). Inf never.
  bool nan_means_missing = false;
};

template <class T>
struct Array {
  Shape shape;
  std::vector<T> data;
  std::size_t size() const { return data.size(); }
};

// The HDF5 element types the project stores, with their names in errors and docs.
template <class T>
hid_t native_type();
template <class T>
const char* type_name();

class Hdf5File {
 public:
  static Hdf5File create(const std::string& path);  // truncates
  static Hdf5File open_read_only(const std::string& path);
  ~Hdf5File();
  Hdf5File(Hdf5File&& other) noexcept;
  Hdf5File& operator=(Hdf5File&& other) noexcept;
  Hdf5File(const Hdf5File&) = delete;
  Hdf5File& operator=(const Hdf5File&) = delete;

  const std::string& path() const { return path_; }
  // Closes the file; throws (naming the path and the system error) when the final write fails.
  void close();
  void flush();

  bool exists(const std::string& object) const;
  void create_group(const std::string& group);

  template <class T>
  void write(const std::string& dataset, const T* data, const Shape& shape,
             const DatasetOptions& options = {});
  template <class T>
  void write(const std::string& dataset, const std::vector<T>& data, const Shape& shape,
             const DatasetOptions& options = {}) {
    write(dataset, data.data(), shape, options);
  }
  // Reads a whole dataset; the stored element type must be exactly T.
  template <class T>
  Array<T> read(const std::string& dataset) const;
  Shape shape(const std::string& dataset) const;
  std::string element_type_name(const std::string& dataset) const;
  // Raw bytes of a dataset of any supported type (for content hashing).
  // Any numeric dataset converted to float by HDF5 (user-supplied stacks: uint16, float64, ...).
  Array<float> read_as_float(const std::string& dataset) const;
  std::vector<unsigned char> read_bytes(const std::string& dataset) const;
  // Names of all datasets below the root, depth first, sorted at each level.
  std::vector<std::string> dataset_names() const;

  void set_attribute(const std::string& object, const std::string& name, const std::string& value);
  void set_attribute(const std::string& object, const std::string& name, std::int64_t value);
  void set_attribute(const std::string& object, const std::string& name, double value);
  void set_attribute(const std::string& object, const std::string& name,
                     const std::vector<double>& value);
  bool has_attribute(const std::string& object, const std::string& name) const;
  std::string string_attribute(const std::string& object, const std::string& name) const;
  std::int64_t int_attribute(const std::string& object, const std::string& name) const;
  double double_attribute(const std::string& object, const std::string& name) const;
  std::vector<double> double_array_attribute(const std::string& object,
                                             const std::string& name) const;

 private:
  Hdf5File(hid_t id, std::string path) : id_(id), path_(std::move(path)) {}
  [[noreturn]] void fail(const std::string& object, const std::string& what) const;

  hid_t id_ = -1;
  std::string path_;
};

// HDF5 library version "major.minor.release".
std::string hdf5_version_string();

}  // namespace lwir::io
