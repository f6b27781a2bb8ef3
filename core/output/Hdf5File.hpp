#pragma once
// RAII access to one HDF5 file through the C API (HDF5 1.10). Every HDF5 failure becomes an
// Hdf5Error naming the file, the object path and HDF5's own reason; HDF5's default printing of its
// error stack to stderr is switched off on every thread that uses this class.
// Files are written in the checksummed HDF5 1.10 format (superblock 3, object headers 2, chunk
// indexes of 1.10) with a Fletcher32 checksum on every dataset's stored data and fixed-length
// strings only (variable-length ones live in the global heap, which has no checksum). Reading
// accepts only that: an existing file passes the superblock gate (Hdf5Superblock.hpp) before
// libhdf5 opens it, and a dataset without Fletcher32 or a variable-length string is refused.
#include <concepts>
#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "core/geometry/Vec3.hpp"

namespace liqdem {

struct Hdf5Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Element types a dataset can hold (stored little-endian: IEEE f64, i32, u8).
template <class T>
concept Hdf5Element =
    std::same_as<T, double> || std::same_as<T, std::int32_t> || std::same_as<T, std::uint8_t>;

// A scalar attribute: double (H5T_IEEE_F64LE), integer (H5T_STD_I64LE) or UTF-8 string.
using AttributeValue = std::variant<double, std::int64_t, std::string>;

// A dataset grown along its first dimension: 1-D (columns == 0) or rows x columns.
struct ExtendibleLayout {
  std::size_t columns = 0;
  std::size_t chunk_rows = 1024;  // HDF5 chunk length along the growing dimension
  int gzip_level = 0;             // 0 uncompressed, 1..9 deflate (with byte shuffle)
};

class Hdf5File {
 public:
  enum class Access { Create, ReadOnly, ReadWrite };  // Create truncates an existing file

  Hdf5File(std::filesystem::path path, Access access);
  ~Hdf5File();
  Hdf5File(Hdf5File&& other) noexcept;
  Hdf5File& operator=(Hdf5File&& other) noexcept;
  Hdf5File(const Hdf5File&) = delete;
  Hdf5File& operator=(const Hdf5File&) = delete;

  const std::filesystem::path& path() const { return path_; }
  void flush();
  void close();  // releases the file now, reporting a failure; later calls fail

  // Paths are absolute ("/series/energy/time"); creating an object creates its missing parents.
  void create_group(const std::string& path);  // an existing group is left as it is
  bool exists(const std::string& path) const;
  bool is_group(const std::string& path) const;  // false for a dataset
  std::vector<std::string> children(const std::string& group) const;  // link names, sorted
  void remove(const std::string& path);  // unlinks; HDF5 does not shrink the file

  // Whole datasets. dims gives the shape (row-major); their product must equal values.size().
  // gzip_level > 0 stores the dataset chunked and deflated.
  template <Hdf5Element T>
  void write(const std::string& path, std::span<const T> values,
             const std::vector<std::size_t>& dims, int gzip_level = 0);
  template <Hdf5Element T>
  void write(const std::string& path, const std::vector<T>& values, int gzip_level = 0) {
    write<T>(path, std::span<const T>(values), {values.size()}, gzip_level);
  }
  void write(const std::string& path, const std::vector<Vec3>& values, int gzip_level = 0);  // N x 3
  void write_string(const std::string& path, const std::string& text);  // one UTF-8 string

  std::vector<std::size_t> dims(const std::string& path) const;
  template <Hdf5Element T>
  bool holds(const std::string& path) const;  // the dataset's element type is T
  template <Hdf5Element T>
  std::vector<T> read(const std::string& path) const;  // row-major, element type must match
  std::vector<Vec3> read_vec3(const std::string& path) const;  // requires an N x 3 dataset
  std::string read_string(const std::string& path) const;

  // Extendible datasets for time series: created empty, grown by whole rows.
  template <Hdf5Element T>
  void create_extendible(const std::string& path, const ExtendibleLayout& layout);
  template <Hdf5Element T>
  void append(const std::string& path, std::span<const T> rows);  // row-major, whole rows

  // Scalar attributes on any group or dataset; setting an existing name replaces it.
  void set_attribute(const std::string& object, const std::string& name, const AttributeValue& value);
  bool has_attribute(const std::string& object, const std::string& name) const;
  std::vector<std::string> attribute_names(const std::string& object) const;  // sorted
  AttributeValue attribute(const std::string& object, const std::string& name) const;
  double attribute_double(const std::string& object, const std::string& name) const;
  std::int64_t attribute_int(const std::string& object, const std::string& name) const;
  std::string attribute_string(const std::string& object, const std::string& name) const;

 private:
  // reason empty: HDF5's own error stack gives it.
  [[noreturn]] void fail(const std::string& action, const std::string& object,
                         const std::string& reason = {}) const;
  std::int64_t check(std::int64_t id, const std::string& action, const std::string& object) const;
  // Refuses a dataset whose stored data carry no Fletcher32 checksum (libhdf5 verifies it on read).
  void require_checksummed(std::int64_t dataset, const std::string& path) const;

  std::filesystem::path path_;
  std::int64_t file_ = -1;  // hid_t
};

}  // namespace liqdem
