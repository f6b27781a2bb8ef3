#include "core/output/Hdf5File.hpp"

#include "core/output/Hdf5Superblock.hpp"

#include <hdf5.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <numeric>
#include <sstream>
#include <type_traits>
#include <utility>

namespace liqdem {
namespace {

static_assert(std::is_same_v<hid_t, std::int64_t>, "Hdf5File stores hid_t as std::int64_t");

// HDF5 keeps its error stack (and whether to print it) per thread in the thread-safe build.
void quiet_errors_on_this_thread() {
  thread_local bool quiet = false;
  if (!quiet) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    quiet = true;
  }
}

// Owns one HDF5 identifier and closes it with the function matching its kind.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

herr_t collect_error(unsigned, const H5E_error2_t* error, void* messages) {
  auto& out = *static_cast<std::vector<std::string>*>(messages);
  if (error->desc && *error->desc) out.emplace_back(error->desc);
  return 0;
}

// HDF5's innermost (most specific) message, first line only; clears the stack. The outer
// messages only repeat which internal layers the failure passed through.
std::string error_stack_reason() {
  std::vector<std::string> messages;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, collect_error, &messages);
  H5Eclear2(H5E_DEFAULT);
  if (messages.empty()) return "HDF5 gave no reason";
  return messages.front().substr(0, messages.front().find('\n'));
}

template <class T>
struct ElementType;
template <>
struct ElementType<double> {
  static hid_t memory() { return H5T_NATIVE_DOUBLE; }
  static hid_t stored() { return H5T_IEEE_F64LE; }
  static constexpr H5T_class_t type_class = H5T_FLOAT;
  static constexpr H5T_sign_t sign = H5T_SGN_ERROR;  // not asked for floats
  static constexpr const char* name = "float64";
};
template <>
struct ElementType<std::int32_t> {
  static hid_t memory() { return H5T_NATIVE_INT32; }
  static hid_t stored() { return H5T_STD_I32LE; }
  static constexpr H5T_class_t type_class = H5T_INTEGER;
  static constexpr H5T_sign_t sign = H5T_SGN_2;
  static constexpr const char* name = "int32";
};
template <>
struct ElementType<std::uint8_t> {
  static hid_t memory() { return H5T_NATIVE_UINT8; }
  static hid_t stored() { return H5T_STD_U8LE; }
  static constexpr H5T_class_t type_class = H5T_INTEGER;
  static constexpr H5T_sign_t sign = H5T_SGN_NONE;
  static constexpr const char* name = "uint8";
};

std::string describe_type(hid_t type) {
  const std::size_t bytes = H5Tget_size(type);
  switch (H5Tget_class(type)) {
    case H5T_FLOAT: return "float" + std::to_string(8 * bytes);
    case H5T_INTEGER:
      return (H5Tget_sign(type) == H5T_SGN_NONE ? "uint" : "int") + std::to_string(8 * bytes);
    case H5T_STRING: return "string";
    default: return "a non-numeric type";
  }
}

template <class T>
bool type_matches(hid_t type) {
  using E = ElementType<T>;
  if (H5Tget_class(type) != E::type_class || H5Tget_size(type) != sizeof(T)) return false;
  return E::type_class != H5T_INTEGER || H5Tget_sign(type) == E::sign;
}

std::size_t product(const std::vector<std::size_t>& dims) {
  return std::accumulate(dims.begin(), dims.end(), std::size_t{1}, std::multiplies<>());
}

std::vector<hsize_t> to_hsize(const std::vector<std::size_t>& dims) {
  return {dims.begin(), dims.end()};
}

std::string shape_text(const std::vector<std::size_t>& dims) {
  std::string s = "(";
  for (std::size_t i = 0; i < dims.size(); ++i) s += (i ? " x " : "") + std::to_string(dims[i]);
  return s + ")";
}

// A fixed-length UTF-8 string type of the text's length (at least 1, which HDF5 requires),
// null-padded: stored in the object header or the dataset's checksummed chunk, not the global heap.
hid_t fixed_string_type(std::size_t length) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  if (type < 0) return type;
  if (H5Tset_size(type, std::max<std::size_t>(length, 1)) < 0 ||
      H5Tset_strpad(type, H5T_STR_NULLPAD) < 0 || H5Tset_cset(type, H5T_CSET_UTF8) < 0) {
    H5Tclose(type);
    return -1;
  }
  return type;
}

// The checksummed 1.10 format for everything this process creates (Hdf5File.hpp).
hid_t checksummed_format_list() {
  const hid_t list = H5Pcreate(H5P_FILE_ACCESS);
  if (list >= 0 && H5Pset_libver_bounds(list, H5F_LIBVER_V110, H5F_LIBVER_V110) < 0) {
    H5Pclose(list);
    return -1;
  }
  return list;
}

// Whether this process holds the file open for writing: libhdf5 then shares that open file with
// a reader, whose view is the writer's, not the bytes on disk (H5Fget_obj_ids lists the files
// libhdf5 has open).
bool open_for_writing_here(const std::filesystem::path& path) {
  const ssize_t count = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_FILE);
  if (count <= 0) return false;
  std::vector<hid_t> files(static_cast<std::size_t>(count));
  const ssize_t listed = H5Fget_obj_ids(H5F_OBJ_ALL, H5F_OBJ_FILE, files.size(), files.data());
  for (ssize_t i = 0; i < listed; ++i) {
    unsigned intent = 0;
    if (H5Fget_intent(files[i], &intent) < 0 || !(intent & H5F_ACC_RDWR)) continue;
    std::string name(static_cast<std::size_t>(std::max<ssize_t>(H5Fget_name(files[i], nullptr, 0), 0)), '\0');
    if (name.empty() || H5Fget_name(files[i], name.data(), name.size() + 1) < 0) continue;
    std::error_code error;
    if (std::filesystem::equivalent(name, path, error)) return true;
  }
  return false;
}

// Chunked storage whose every chunk carries a Fletcher32 checksum, verified by libhdf5 on read;
// gzip_level > 0 shuffles and deflates first, so the checksum covers the stored bytes the
// inflater is given.
template <class Fail>
void set_checksummed_chunks(hid_t create, const std::vector<hsize_t>& chunk, int gzip_level,
                            Fail&& fail) {
  if (H5Pset_chunk(create, static_cast<int>(chunk.size()), chunk.data()) < 0) fail("cannot set chunking");
  if (gzip_level > 0 && (H5Pset_shuffle(create) < 0 ||
                         H5Pset_deflate(create, static_cast<unsigned>(gzip_level)) < 0))
    fail("cannot set gzip compression");
  if (H5Pset_fletcher32(create) < 0) fail("cannot set the Fletcher32 checksum");
}

// Link creation that makes missing parent groups, so "/a/b/c" can be created in one call.
hid_t intermediate_groups_list() {
  const hid_t list = H5Pcreate(H5P_LINK_CREATE);
  if (list >= 0 && H5Pset_create_intermediate_group(list, 1) < 0) {
    H5Pclose(list);
    return -1;
  }
  return list;
}

herr_t collect_name(hid_t, const char* name, const H5L_info_t*, void* names) {
  static_cast<std::vector<std::string>*>(names)->emplace_back(name);
  return 0;
}

herr_t collect_attribute_name(hid_t, const char* name, const H5A_info_t*, void* names) {
  static_cast<std::vector<std::string>*>(names)->emplace_back(name);
  return 0;
}

}  // namespace

Hdf5File::Hdf5File(std::filesystem::path path, Access access) : path_(std::move(path)) {
  quiet_errors_on_this_thread();
  if (access == Access::Create) {
    Handle format(check(checksummed_format_list(), "cannot make a file access list", "/"), H5Pclose);
    file_ = H5Fcreate(path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, format.get());
    if (file_ < 0) fail("cannot create the file", "/");
    return;
  }
  if (!std::filesystem::exists(path_)) fail("cannot open the file", "/", "no such file");
  if (const auto refusal = superblock_refusal(path_, open_for_writing_here(path_)))
    fail("cannot open the file", "/", *refusal);
  Handle format(check(checksummed_format_list(), "cannot make a file access list", "/"), H5Pclose);
  file_ = H5Fopen(path_.c_str(), access == Access::ReadOnly ? H5F_ACC_RDONLY : H5F_ACC_RDWR,
                  format.get());
  if (file_ < 0) fail("cannot open the file", "/");
}

Hdf5File::~Hdf5File() {
  if (file_ >= 0) H5Fclose(file_);
}

Hdf5File::Hdf5File(Hdf5File&& other) noexcept
    : path_(std::move(other.path_)), file_(std::exchange(other.file_, -1)) {}

Hdf5File& Hdf5File::operator=(Hdf5File&& other) noexcept {
  if (this != &other) {
    if (file_ >= 0) H5Fclose(file_);
    path_ = std::move(other.path_);
    file_ = std::exchange(other.file_, -1);
  }
  return *this;
}

void Hdf5File::fail(const std::string& action, const std::string& object,
                    const std::string& reason) const {
  throw Hdf5Error("HDF5 file '" + path_.string() + "', object '" + object + "': " + action + ": " +
                  (reason.empty() ? error_stack_reason() : reason));
}

std::int64_t Hdf5File::check(std::int64_t id, const std::string& action,
                             const std::string& object) const {
  if (id < 0) fail(action, object);
  return id;
}

void Hdf5File::flush() {
  quiet_errors_on_this_thread();
  check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "cannot flush", "/");
}

void Hdf5File::close() {
  quiet_errors_on_this_thread();
  if (file_ < 0) return;
  const herr_t closed = H5Fclose(std::exchange(file_, -1));
  check(closed, "cannot close the file", "/");
}

void Hdf5File::create_group(const std::string& path) {
  quiet_errors_on_this_thread();
  if (exists(path)) {
    Handle group(H5Gopen2(file_, path.c_str(), H5P_DEFAULT), H5Gclose);
    if (group.get() < 0) fail("exists but is not a group", path);
    return;
  }
  Handle links(check(intermediate_groups_list(), "cannot make a link list", path), H5Pclose);
  Handle group(H5Gcreate2(file_, path.c_str(), links.get(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  check(group.get(), "cannot create group", path);
}

bool Hdf5File::exists(const std::string& path) const {
  quiet_errors_on_this_thread();
  std::string prefix;
  std::istringstream parts(path);
  for (std::string part; std::getline(parts, part, '/');) {
    if (part.empty()) continue;
    prefix += "/" + part;
    const htri_t found = H5Lexists(file_, prefix.c_str(), H5P_DEFAULT);
    if (found < 0) fail("cannot look up", prefix);
    if (found == 0) return false;
  }
  return true;
}

bool Hdf5File::is_group(const std::string& path) const {
  quiet_errors_on_this_thread();
  H5O_info_t info;
  check(H5Oget_info_by_name2(file_, path.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT),
        "cannot look up", path);
  return info.type == H5O_TYPE_GROUP;
}

std::vector<std::string> Hdf5File::children(const std::string& group) const {
  quiet_errors_on_this_thread();
  Handle g(check(H5Gopen2(file_, group.c_str(), H5P_DEFAULT), "cannot open group", group),
           H5Gclose);
  std::vector<std::string> names;
  check(H5Literate(g.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_name, &names),
        "cannot list group", group);
  return names;
}

void Hdf5File::remove(const std::string& path) {
  quiet_errors_on_this_thread();
  check(H5Ldelete(file_, path.c_str(), H5P_DEFAULT), "cannot remove", path);
}

template <Hdf5Element T>
void Hdf5File::write(const std::string& path, std::span<const T> values,
                     const std::vector<std::size_t>& dims, int gzip_level) {
  quiet_errors_on_this_thread();
  if (product(dims) != values.size())
    throw std::invalid_argument("HDF5 dataset '" + path + "': shape " + shape_text(dims) +
                                " does not hold " + std::to_string(values.size()) + " values");
  if (gzip_level < 0 || gzip_level > 9)
    throw std::invalid_argument("HDF5 dataset '" + path + "': gzip level " +
                                std::to_string(gzip_level) + " is outside 0..9");
  if (dims.empty())
    throw std::invalid_argument("HDF5 dataset '" + path +
                                "': a scalar cannot be chunked, so it would carry no checksum; "
                                "store it as an attribute");
  const auto shape = to_hsize(dims);
  Handle space(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr), H5Sclose);
  check(space.get(), "cannot make a dataspace", path);
  Handle create(check(H5Pcreate(H5P_DATASET_CREATE), "cannot make a property list", path),
                H5Pclose);
  if (values.size() > 0) {  // an empty dataset stores no data, so nothing to check
    // Chunks of about 1 MiB along the first dimension, whole extent along the others.
    auto chunk = shape;
    const std::size_t row_bytes = sizeof(T) * values.size() / dims[0];
    chunk[0] = std::clamp<hsize_t>((std::size_t{1} << 20) / row_bytes, 1, shape[0]);
    set_checksummed_chunks(create.get(), chunk, gzip_level,
                           [&](const std::string& action) { fail(action, path); });
  }
  Handle links(check(intermediate_groups_list(), "cannot make a link list", path), H5Pclose);
  Handle dataset(H5Dcreate2(file_, path.c_str(), ElementType<T>::stored(), space.get(),
                            links.get(), create.get(), H5P_DEFAULT),
                 H5Dclose);
  check(dataset.get(), "cannot create dataset", path);
  if (!values.empty())
    check(H5Dwrite(dataset.get(), ElementType<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT,
                   values.data()),
          "cannot write dataset", path);
}

void Hdf5File::write(const std::string& path, const std::vector<Vec3>& values, int gzip_level) {
  std::vector<double> flat;
  flat.reserve(3 * values.size());
  for (const auto& v : values) flat.insert(flat.end(), {v.x(), v.y(), v.z()});
  write<double>(path, std::span<const double>(flat), {values.size(), 3}, gzip_level);
}

void Hdf5File::write_string(const std::string& path, const std::string& text) {
  quiet_errors_on_this_thread();
  // One element, not a scalar, so that it can be chunked and carry its checksum.
  Handle type(check(fixed_string_type(text.size()), "cannot make a string type", path), H5Tclose);
  const hsize_t one = 1;
  Handle space(check(H5Screate_simple(1, &one, nullptr), "cannot make a dataspace", path), H5Sclose);
  Handle create(check(H5Pcreate(H5P_DATASET_CREATE), "cannot make a property list", path),
                H5Pclose);
  set_checksummed_chunks(create.get(), {1}, 0, [&](const std::string& action) { fail(action, path); });
  Handle links(check(intermediate_groups_list(), "cannot make a link list", path), H5Pclose);
  Handle dataset(H5Dcreate2(file_, path.c_str(), type.get(), space.get(), links.get(),
                            create.get(), H5P_DEFAULT),
                 H5Dclose);
  check(dataset.get(), "cannot create dataset", path);
  std::string stored = text;
  stored.resize(std::max<std::size_t>(text.size(), 1), '\0');
  check(H5Dwrite(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, stored.data()),
        "cannot write string", path);
}

std::vector<std::size_t> Hdf5File::dims(const std::string& path) const {
  quiet_errors_on_this_thread();
  Handle dataset(check(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), "cannot open dataset", path),
                 H5Dclose);
  Handle space(check(H5Dget_space(dataset.get()), "cannot read the shape", path), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  check(rank, "cannot read the rank", path);
  std::vector<hsize_t> shape(static_cast<std::size_t>(rank));
  check(H5Sget_simple_extent_dims(space.get(), shape.data(), nullptr), "cannot read the shape",
        path);
  return {shape.begin(), shape.end()};
}

template <Hdf5Element T>
bool Hdf5File::holds(const std::string& path) const {
  quiet_errors_on_this_thread();
  Handle dataset(check(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), "cannot open dataset", path),
                 H5Dclose);
  Handle type(check(H5Dget_type(dataset.get()), "cannot read the type", path), H5Tclose);
  return type_matches<T>(type.get());
}

// A damaged file can claim any shape; a dataset far larger than any liqdem writes (a snapshot of
// 200,000 grains is 4.8 MB) is refused before it is allocated.
constexpr std::size_t kLargestReadBytes = std::size_t{256} << 20;

template <Hdf5Element T>
std::vector<T> Hdf5File::read(const std::string& path) const {
  quiet_errors_on_this_thread();
  const auto shape = dims(path);
  std::size_t count = 1;
  for (const auto extent : shape) {
    if (extent != 0 && count > kLargestReadBytes / sizeof(T) / extent)
      fail("cannot read", path,
           "its shape " + shape_text(shape) + " is larger than the reader's limit of " +
               std::to_string(kLargestReadBytes >> 20) + " MiB (a damaged file?)");
    count *= extent;
  }
  Handle dataset(check(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), "cannot open dataset", path),
                 H5Dclose);
  Handle type(check(H5Dget_type(dataset.get()), "cannot read the type", path), H5Tclose);
  if (!type_matches<T>(type.get()))
    fail("cannot read as " + std::string(ElementType<T>::name), path,
         "the dataset holds " + describe_type(type.get()));
  std::vector<T> values(count);
  if (count > 0) require_checksummed(dataset.get(), path);
  if (count > 0)
    check(H5Dread(dataset.get(), ElementType<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT,
                  values.data()),
          "cannot read dataset", path);
  return values;
}

std::vector<Vec3> Hdf5File::read_vec3(const std::string& path) const {
  const auto shape = dims(path);
  if (shape.size() != 2 || shape[1] != 3)
    fail("cannot read as N x 3 vectors", path, "the dataset's shape is " + shape_text(shape));
  const auto flat = read<double>(path);
  std::vector<Vec3> values(shape[0]);
  for (std::size_t i = 0; i < values.size(); ++i)
    values[i] = Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
  return values;
}

namespace {

// Reads one scalar string, variable-length or fixed-length, through read_into(memory_type, buffer).
template <class Fail>
std::string read_scalar_string(hid_t stored, hid_t space,
                               const std::function<herr_t(hid_t, void*)>& read_into, Fail&& fail) {
  if (H5Tget_class(stored) != H5T_STRING) fail("a string was expected, found " + describe_type(stored));
  if (H5Sget_simple_extent_npoints(space) != 1) fail("a single string was expected");
  if (H5Tis_variable_str(stored) != 0)
    fail("a variable-length string, which liqdem does not write: its bytes would live in the "
         "global heap, which carries no checksum (edited with another tool?)");
  // The type's size is the string's: a damaged or crafted file may claim gigabytes.
  if (H5Tget_size(stored) > kLargestReadBytes)
    fail("a string of " + std::to_string(H5Tget_size(stored)) + " bytes, over the reader's limit of " +
         std::to_string(kLargestReadBytes >> 20) + " MiB (a damaged file?)");
  std::string text(H5Tget_size(stored), '\0');
  if (read_into(stored, text.data()) < 0) fail("");
  const bool space_padded = H5Tget_strpad(stored) == H5T_STR_SPACEPAD;
  text.erase(std::min(text.find('\0'), text.size()));
  if (space_padded) text.erase(text.find_last_not_of(' ') + 1);
  return text;
}

}  // namespace

std::string Hdf5File::read_string(const std::string& path) const {
  quiet_errors_on_this_thread();
  Handle dataset(check(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), "cannot open dataset", path),
                 H5Dclose);
  Handle type(check(H5Dget_type(dataset.get()), "cannot read the type", path), H5Tclose);
  Handle space(check(H5Dget_space(dataset.get()), "cannot read the shape", path), H5Sclose);
  require_checksummed(dataset.get(), path);
  return read_scalar_string(
      type.get(), space.get(),
      [&](hid_t memory, void* buffer) {
        return H5Dread(dataset.get(), memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer);
      },
      [&](const std::string& reason) { fail("cannot read string", path, reason); });
}

void Hdf5File::require_checksummed(std::int64_t dataset, const std::string& path) const {
  Handle create(check(H5Dget_create_plist(dataset), "cannot read the layout", path), H5Pclose);
  // Filters apply to chunks only: a crafted file may list Fletcher32 beside another layout.
  if (H5Pget_layout(create.get()) != H5D_CHUNKED)
    fail("cannot read", path,
         "its data are not stored in checksummed chunks, as liqdem writes every dataset with data "
         "(written or edited by another tool?)");
  unsigned flags = 0;
  std::size_t values = 0;
  unsigned filter_config = 0;
  if (H5Pget_filter_by_id2(create.get(), H5Z_FILTER_FLETCHER32, &flags, &values, nullptr, 0,
                           nullptr, &filter_config) < 0) {
    H5Eclear2(H5E_DEFAULT);
    fail("cannot read", path,
         "its stored data carry no Fletcher32 checksum, which liqdem writes on every dataset "
         "(written or edited by another tool?)");
  }
}

template <Hdf5Element T>
void Hdf5File::create_extendible(const std::string& path, const ExtendibleLayout& layout) {
  quiet_errors_on_this_thread();
  if (layout.chunk_rows == 0)
    throw std::invalid_argument("HDF5 dataset '" + path + "': chunk_rows must be at least 1");
  if (layout.gzip_level < 0 || layout.gzip_level > 9)
    throw std::invalid_argument("HDF5 dataset '" + path + "': gzip level " +
                                std::to_string(layout.gzip_level) + " is outside 0..9");
  std::vector<hsize_t> shape{0}, max_shape{H5S_UNLIMITED}, chunk{layout.chunk_rows};
  if (layout.columns > 0) {
    shape.push_back(layout.columns);
    max_shape.push_back(layout.columns);
    chunk.push_back(layout.columns);
  }
  const int rank = static_cast<int>(shape.size());
  Handle space(check(H5Screate_simple(rank, shape.data(), max_shape.data()),
                     "cannot make a dataspace", path),
               H5Sclose);
  Handle create(check(H5Pcreate(H5P_DATASET_CREATE), "cannot make a property list", path),
                H5Pclose);
  set_checksummed_chunks(create.get(), chunk, layout.gzip_level,
                         [&](const std::string& action) { fail(action, path); });
  Handle links(check(intermediate_groups_list(), "cannot make a link list", path), H5Pclose);
  Handle dataset(H5Dcreate2(file_, path.c_str(), ElementType<T>::stored(), space.get(),
                            links.get(), create.get(), H5P_DEFAULT),
                 H5Dclose);
  check(dataset.get(), "cannot create extendible dataset", path);
}

template <Hdf5Element T>
void Hdf5File::append(const std::string& path, std::span<const T> rows) {
  quiet_errors_on_this_thread();
  auto shape = to_hsize(dims(path));
  if (shape.empty() || shape.size() > 2)
    fail("cannot append", path, "only 1-D and 2-D datasets grow by rows");
  const std::size_t columns = shape.size() == 2 ? shape[1] : 1;
  if (rows.size() % columns != 0)
    throw std::invalid_argument("HDF5 dataset '" + path + "': " + std::to_string(rows.size()) +
                                " values are not whole rows of " + std::to_string(columns));
  const hsize_t added = rows.size() / columns;
  if (added == 0) return;
  Handle dataset(check(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), "cannot open dataset", path),
                 H5Dclose);
  Handle type(check(H5Dget_type(dataset.get()), "cannot read the type", path), H5Tclose);
  if (!type_matches<T>(type.get()))
    fail("cannot append " + std::string(ElementType<T>::name), path,
         "the dataset holds " + describe_type(type.get()));
  std::vector<hsize_t> start(shape.size(), 0), count = shape;
  start[0] = shape[0];
  count[0] = added;
  shape[0] += added;
  check(H5Dset_extent(dataset.get(), shape.data()), "cannot extend dataset", path);
  Handle file_space(check(H5Dget_space(dataset.get()), "cannot read the shape", path), H5Sclose);
  check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                            nullptr),
        "cannot select the new rows", path);
  Handle memory_space(check(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr),
                            "cannot make a dataspace", path),
                      H5Sclose);
  check(H5Dwrite(dataset.get(), ElementType<T>::memory(), memory_space.get(), file_space.get(),
                 H5P_DEFAULT, rows.data()),
        "cannot append rows", path);
}

void Hdf5File::set_attribute(const std::string& object, const std::string& name,
                             const AttributeValue& value) {
  quiet_errors_on_this_thread();
  const std::string where = object + "@" + name;
  Handle target(check(H5Oopen(file_, object.c_str(), H5P_DEFAULT), "cannot open object", object),
                H5Oclose);
  const htri_t present = H5Aexists(target.get(), name.c_str());
  check(present, "cannot look up attribute", where);
  if (present > 0) check(H5Adelete(target.get(), name.c_str()), "cannot replace attribute", where);
  Handle space(check(H5Screate(H5S_SCALAR), "cannot make a dataspace", where), H5Sclose);
  const auto write_with = [&](hid_t stored, hid_t memory, const void* data) {
    Handle attribute(H5Acreate2(target.get(), name.c_str(), stored, space.get(), H5P_DEFAULT,
                                H5P_DEFAULT),
                     H5Aclose);
    check(attribute.get(), "cannot create attribute", where);
    check(H5Awrite(attribute.get(), memory, data), "cannot write attribute", where);
  };
  if (const auto* number = std::get_if<double>(&value)) {
    write_with(H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, number);
  } else if (const auto* integer = std::get_if<std::int64_t>(&value)) {
    write_with(H5T_STD_I64LE, H5T_NATIVE_INT64, integer);
  } else {
    const auto& text = std::get<std::string>(value);
    Handle type(check(fixed_string_type(text.size()), "cannot make a string type", where), H5Tclose);
    std::string stored = text;
    stored.resize(std::max<std::size_t>(text.size(), 1), '\0');
    write_with(type.get(), type.get(), stored.data());
  }
}

bool Hdf5File::has_attribute(const std::string& object, const std::string& name) const {
  quiet_errors_on_this_thread();
  const htri_t present = H5Aexists_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT);
  check(present, "cannot look up attribute", object + "@" + name);
  return present > 0;
}

std::vector<std::string> Hdf5File::attribute_names(const std::string& object) const {
  quiet_errors_on_this_thread();
  Handle target(check(H5Oopen(file_, object.c_str(), H5P_DEFAULT), "cannot open object", object),
                H5Oclose);
  std::vector<std::string> names;
  check(H5Aiterate2(target.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_attribute_name,
                    &names),
        "cannot list attributes", object);
  return names;
}

AttributeValue Hdf5File::attribute(const std::string& object, const std::string& name) const {
  quiet_errors_on_this_thread();
  const std::string where = object + "@" + name;
  Handle attribute(H5Aopen_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose);
  check(attribute.get(), "cannot open attribute", where);
  Handle type(check(H5Aget_type(attribute.get()), "cannot read the type", where), H5Tclose);
  Handle space(check(H5Aget_space(attribute.get()), "cannot read the shape", where), H5Sclose);
  const auto type_class = H5Tget_class(type.get());
  if (type_class == H5T_STRING)
    return read_scalar_string(
        type.get(), space.get(),
        [&](hid_t memory, void* buffer) { return H5Aread(attribute.get(), memory, buffer); },
        [&](const std::string& reason) { fail("cannot read attribute", where, reason); });
  if (H5Sget_simple_extent_npoints(space.get()) != 1)
    fail("cannot read attribute", where, "a scalar was expected");
  if (type_class == H5T_FLOAT) {
    double number = 0.0;
    check(H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, &number), "cannot read attribute", where);
    return number;
  }
  if (type_class == H5T_INTEGER) {
    std::int64_t integer = 0;
    check(H5Aread(attribute.get(), H5T_NATIVE_INT64, &integer), "cannot read attribute", where);
    return integer;
  }
  fail("cannot read attribute", where, "it holds " + describe_type(type.get()));
}

namespace {
template <class T>
T attribute_as(const AttributeValue& value, const char* expected,
               const std::function<void(const std::string&)>& fail) {
  if (const auto* v = std::get_if<T>(&value)) return *v;
  const char* found = std::holds_alternative<double>(value)         ? "a double"
                      : std::holds_alternative<std::int64_t>(value) ? "an integer"
                                                                    : "a string";
  fail(std::string("it is ") + found + ", " + expected + " was expected");
  return T{};
}
}  // namespace

double Hdf5File::attribute_double(const std::string& object, const std::string& name) const {
  return attribute_as<double>(attribute(object, name), "a double", [&](const std::string& r) {
    fail("cannot read attribute", object + "@" + name, r);
  });
}

std::int64_t Hdf5File::attribute_int(const std::string& object, const std::string& name) const {
  return attribute_as<std::int64_t>(attribute(object, name), "an integer",
                                    [&](const std::string& r) {
                                      fail("cannot read attribute", object + "@" + name, r);
                                    });
}

std::string Hdf5File::attribute_string(const std::string& object, const std::string& name) const {
  return attribute_as<std::string>(attribute(object, name), "a string", [&](const std::string& r) {
    fail("cannot read attribute", object + "@" + name, r);
  });
}

#define LIQDEM_HDF5_ELEMENT(T)                                                                \
  template void Hdf5File::write<T>(const std::string&, std::span<const T>,                   \
                                   const std::vector<std::size_t>&, int);                    \
  template std::vector<T> Hdf5File::read<T>(const std::string&) const;                      \
  template bool Hdf5File::holds<T>(const std::string&) const;                               \
  template void Hdf5File::create_extendible<T>(const std::string&, const ExtendibleLayout&); \
  template void Hdf5File::append<T>(const std::string&, std::span<const T>);
LIQDEM_HDF5_ELEMENT(double)
LIQDEM_HDF5_ELEMENT(std::int32_t)
LIQDEM_HDF5_ELEMENT(std::uint8_t)
#undef LIQDEM_HDF5_ELEMENT

}  // namespace liqdem
