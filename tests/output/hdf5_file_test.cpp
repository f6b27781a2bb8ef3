#include "core/output/Hdf5File.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <iterator>
#include <limits>
#include <thread>

#include "core/output/Hdf5Superblock.hpp"
#include "tests/output/ScratchDir.hpp"

namespace liqdem {
namespace {

using test::same_bits;
using test::ScratchDir;

std::string error_of(const std::function<void()>& action) {
  try {
    action();
  } catch (const Hdf5Error& e) {
    return e.what();
  }
  return "no Hdf5Error";
}

TEST(Hdf5File, EveryDatasetTypeRoundTripsBitForBit) {
  ScratchDir dir;
  const auto file = dir / "types.h5";
  const std::vector<double> doubles{0.0, -0.0, 1.0 / 3.0, std::numeric_limits<double>::denorm_min(),
                                    std::numeric_limits<double>::max(),
                                    std::numeric_limits<double>::quiet_NaN(), -1e-300};
  const std::vector<std::int32_t> ints{0, -1, std::numeric_limits<std::int32_t>::min(),
                                       std::numeric_limits<std::int32_t>::max(), 42};
  const std::vector<std::uint8_t> bytes{0, 1, 2, 3, 4, 255};
  const std::vector<Vec3> vectors{{1.5, -2.25, 1e-12}, {0.0, -0.0, 7.0}};
  const std::vector<double> matrix{1, 2, 3, 4, 5, 6, 7, 8};  // 2 x 4
  const std::vector<std::int32_t> int_matrix{1, -2, 3, -4, 5, -6};  // 3 x 2
  std::vector<double> big(50000);
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = std::sin(0.001 * static_cast<double>(i));
  const std::string text = "{\"scene\": {\"name\": \"caf\xc3\xa9\"},\n \"stages\": []}";
  {
    Hdf5File out(file, Hdf5File::Access::Create);
    out.write("/a/doubles", doubles);
    out.write("/a/ints", ints);
    out.write("/a/bytes", bytes);
    out.write("/b/vectors", vectors);
    out.write<double>("/b/matrix", std::span<const double>(matrix), {2, 4});
    out.write<std::int32_t>("/b/int_matrix", std::span<const std::int32_t>(int_matrix), {3, 2});
    out.write("/c/compressed", big, 6);
    out.write("/c/empty", std::vector<double>{}, 6);
    out.write_string("/c/text", text);
    out.set_attribute("/a/doubles", "units", std::string("m"));
    out.set_attribute("/a", "scale", 2.5);
    out.set_attribute("/a", "steps", std::int64_t{1} << 40);
    out.set_attribute("/a", "scale", -0.125);  // replaces the first value
    out.set_attribute("/", "root_note", std::string());
  }
  const Hdf5File in(file, Hdf5File::Access::ReadOnly);
  EXPECT_TRUE(same_bits(in.read<double>("/a/doubles"), doubles));
  EXPECT_EQ(in.read<std::int32_t>("/a/ints"), ints);
  EXPECT_EQ(in.read<std::uint8_t>("/a/bytes"), bytes);
  EXPECT_TRUE(same_bits(in.read_vec3("/b/vectors"), vectors));
  EXPECT_EQ(in.dims("/b/matrix"), (std::vector<std::size_t>{2, 4}));
  EXPECT_EQ(in.read<double>("/b/matrix"), matrix);
  EXPECT_EQ(in.dims("/b/int_matrix"), (std::vector<std::size_t>{3, 2}));
  EXPECT_EQ(in.read<std::int32_t>("/b/int_matrix"), int_matrix);
  EXPECT_TRUE(same_bits(in.read<double>("/c/compressed"), big));
  EXPECT_EQ(in.dims("/c/empty"), std::vector<std::size_t>{0});
  EXPECT_TRUE(in.read<double>("/c/empty").empty());
  EXPECT_EQ(in.read_string("/c/text"), text);
  EXPECT_EQ(in.attribute_string("/a/doubles", "units"), "m");
  EXPECT_EQ(in.attribute_double("/a", "scale"), -0.125);
  EXPECT_EQ(in.attribute_int("/a", "steps"), std::int64_t{1} << 40);
  EXPECT_EQ(in.attribute_string("/", "root_note"), "");
  EXPECT_TRUE(in.has_attribute("/a", "scale"));
  EXPECT_FALSE(in.has_attribute("/a", "offset"));
  EXPECT_EQ(in.attribute_names("/a"), (std::vector<std::string>{"scale", "steps"}));
  EXPECT_EQ(in.children("/a"), (std::vector<std::string>{"bytes", "doubles", "ints"}));
  EXPECT_TRUE(in.holds<std::uint8_t>("/a/bytes"));
  EXPECT_FALSE(in.holds<std::int32_t>("/a/bytes"));
  EXPECT_TRUE(in.is_group("/b"));
  EXPECT_FALSE(in.is_group("/b/vectors"));
  EXPECT_TRUE(in.exists("/b/vectors"));
  EXPECT_FALSE(in.exists("/b/nothing/deeper"));
  // Deflate must actually have shrunk the smooth 50,000-value series below its raw 400 kB.
  EXPECT_LT(std::filesystem::file_size(file), 8 * big.size());
}

TEST(Hdf5File, AppendsTimeSeriesInChunksAcrossReopening) {
  ScratchDir dir;
  const auto file = dir / "series.h5";
  std::vector<double> expected_1d;
  std::vector<std::int32_t> expected_rows;
  {
    Hdf5File out(file, Hdf5File::Access::Create);
    out.create_extendible<double>("/s/time", {0, 4, 0});
    out.create_extendible<std::int32_t>("/s/rows", {3, 2, 5});
    for (const std::size_t count : {3, 5, 0, 7}) {  // crosses chunk edges of 4 (1-D) and 2 rows
      std::vector<double> piece;
      for (std::size_t i = 0; i < count; ++i)
        piece.push_back(0.1 * static_cast<double>(expected_1d.size() + i));
      out.append<double>("/s/time", piece);
      expected_1d.insert(expected_1d.end(), piece.begin(), piece.end());
      std::vector<std::int32_t> rows;
      for (std::size_t i = 0; i < 3 * count; ++i)
        rows.push_back(static_cast<std::int32_t>(expected_rows.size() + i) * -7);
      out.append<std::int32_t>("/s/rows", rows);
      expected_rows.insert(expected_rows.end(), rows.begin(), rows.end());
    }
    EXPECT_THROW(out.append<std::int32_t>("/s/rows", std::vector<std::int32_t>{1, 2}),
                 std::invalid_argument);
  }
  {
    Hdf5File more(file, Hdf5File::Access::ReadWrite);
    more.append<double>("/s/time", std::vector<double>{99.0});
    expected_1d.push_back(99.0);
  }
  const Hdf5File in(file, Hdf5File::Access::ReadOnly);
  EXPECT_TRUE(same_bits(in.read<double>("/s/time"), expected_1d));
  EXPECT_EQ(in.dims("/s/rows"), (std::vector<std::size_t>{15, 3}));
  EXPECT_EQ(in.read<std::int32_t>("/s/rows"), expected_rows);
  EXPECT_NE(error_of([&] { (void)in.read<double>("/s/rows"); }).find("holds int32"),
            std::string::npos);
}

// A damaged file can claim a shape of any size; the reader refuses one above its limit instead
// of allocating it (a fuzzed file asked for 2.4 GB). The dataset here is chunked and never
// written, so the file stays small while its shape claims 8 GB.
TEST(Hdf5File, RefusesADatasetLargerThanItsLimitBeforeAllocatingIt) {
  ScratchDir dir;
  const auto file = dir / "huge.h5";
  {
    const hid_t access = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_libver_bounds(access, H5F_LIBVER_V110, H5F_LIBVER_V110);
    const hid_t h5 = H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access);
    H5Pclose(access);
    const hsize_t shape[1] = {hsize_t{1} << 30};
    const hsize_t chunk[1] = {1024};
    const hid_t space = H5Screate_simple(1, shape, nullptr);
    const hid_t create = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(create, 1, chunk);
    H5Pset_fletcher32(create);
    const hid_t dataset =
        H5Dcreate2(h5, "/claims", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, create, H5P_DEFAULT);
    ASSERT_GE(dataset, 0);
    H5Dclose(dataset);
    H5Pclose(create);
    H5Sclose(space);
    H5Fclose(h5);
  }
  const Hdf5File reader(file, Hdf5File::Access::ReadOnly);
  const auto message = error_of([&] { reader.read<double>("/claims"); });
  EXPECT_NE(message.find("/claims"), std::string::npos) << message;
  EXPECT_NE(message.find("larger than the reader's limit of 256 MiB"), std::string::npos)
      << message;
}

// The file as it lies on disk.
std::string bytes_of(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void overwrite(const std::filesystem::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
}

// A file of each kind of object the result writer makes: chunked, deflated, extendible and
// empty datasets, a string dataset, attributes of each type.
void write_small_file(const std::filesystem::path& file) {
  Hdf5File out(file, Hdf5File::Access::Create);
  out.write_string("/case", "{\"name\": \"small\"}");
  out.write("/a/doubles", std::vector<double>{1.0, 2.0, 3.0});
  out.write("/a/deflated", std::vector<double>(300, 0.5), 4);
  out.write("/a/empty", std::vector<std::int32_t>{});
  out.create_extendible<double>("/s/time", {0, 4, 4});
  out.append<double>("/s/time", std::vector<double>{0.0, 0.1, 0.2, 0.3, 0.4});
  out.set_attribute("/a", "units", std::string("m"));
  out.set_attribute("/a", "scale", 2.5);
  out.set_attribute("/a", "steps", std::int64_t{7});
}

// Everything write_small_file wrote, read back as one text, so that a changed value shows.
std::string read_small_file(const std::filesystem::path& file) {
  const Hdf5File in(file, Hdf5File::Access::ReadOnly);
  std::ostringstream all;
  all << in.read_string("/case") << '|' << in.attribute_string("/a", "units") << '|'
      << in.attribute_double("/a", "scale") << '|' << in.attribute_int("/a", "steps") << '|'
      << in.read<std::int32_t>("/a/empty").size();
  for (const char* path : {"/a/doubles", "/a/deflated", "/s/time"})
    for (const double v : in.read<double>(path)) all << '|' << v;
  return all.str();
}

// Bob Jenkins' published value for lookup3 (lookup3.c, driver5), and libhdf5's own checksum of
// the superblock it wrote.
TEST(Hdf5File, MetadataChecksumIsLibhdf5sLookup3) {
  const std::string text = "Four score and seven years ago";
  EXPECT_EQ(hdf5_metadata_checksum(std::span(reinterpret_cast<const unsigned char*>(text.data()), text.size())),
            0x17770551u);
  EXPECT_EQ(hdf5_metadata_checksum({}), 0xdeadbeefu);
  ScratchDir dir;
  write_small_file(dir / "small.h5");
  const std::string bytes = bytes_of(dir / "small.h5");
  ASSERT_GE(bytes.size(), 48u);
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::uint32_t stored = b[44] | b[45] << 8 | b[46] << 16 | static_cast<std::uint32_t>(b[47]) << 24;
  EXPECT_EQ(hdf5_metadata_checksum(std::span(b, 44)), stored);
}

// What the writer stores is the checksummed format: superblock 3, version 2 object headers,
// Fletcher32 on every dataset with data, fixed-length strings.
TEST(Hdf5File, WritesTheChecksummedFormat) {
  ScratchDir dir;
  const auto file = dir / "small.h5";
  write_small_file(file);
  EXPECT_EQ(static_cast<int>(bytes_of(file)[8]), 3) << "superblock version";
  const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(h5, 0);
  for (const char* path : {"/case", "/a/doubles", "/a/deflated", "/s/time"}) {
    const hid_t dataset = H5Dopen2(h5, path, H5P_DEFAULT);
    const hid_t create = H5Dget_create_plist(dataset);
    unsigned flags = 0, config = 0;
    std::size_t values = 0;
    EXPECT_GE(H5Pget_filter_by_id2(create, H5Z_FILTER_FLETCHER32, &flags, &values, nullptr, 0,
                                   nullptr, &config), 0)
        << path << " has no Fletcher32";
    H5O_info_t info;
    H5Oget_info2(dataset, &info, H5O_INFO_HDR);
    EXPECT_EQ(info.hdr.version, 2u) << path;
    const hid_t type = H5Dget_type(dataset);
    if (H5Tget_class(type) == H5T_STRING) {
      EXPECT_EQ(H5Tis_variable_str(type), 0) << path;
    }
    H5Tclose(type);
    H5Pclose(create);
    H5Dclose(dataset);
  }
  const hid_t attribute = H5Aopen_by_name(h5, "/a", "units", H5P_DEFAULT, H5P_DEFAULT);
  const hid_t type = H5Aget_type(attribute);
  EXPECT_EQ(H5Tis_variable_str(type), 0);
  H5Tclose(type);
  H5Aclose(attribute);
  H5Fclose(h5);
}

// Accidental damage: a flipped byte anywhere in the file is refused with an Hdf5Error or, where
// it falls on bytes nothing refers to, changes nothing read. It never changes a value silently.
TEST(Hdf5File, AFlippedByteAnywhereIsRefusedOrHarmless) {
  ScratchDir dir;
  const auto file = dir / "small.h5";
  write_small_file(file);
  const std::string intact = bytes_of(file);
  const std::string expected = read_small_file(file);
  std::size_t refused = 0, harmless = 0;
  bool metadata_checksum = false, data_checksum = false;  // libhdf5's own refusals among them
  for (std::size_t at = 0; at < intact.size(); at += 7) {
    std::string damaged = intact;
    damaged[at] = static_cast<char>(damaged[at] ^ 0x10);
    overwrite(file, damaged);
    try {
      EXPECT_EQ(read_small_file(file), expected) << "byte " << at << " changed a value silently";
      ++harmless;
    } catch (const Hdf5Error& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(file.string()), std::string::npos) << message;
      metadata_checksum |= message.find("incorrect metadata checksum") != std::string::npos;
      data_checksum |= message.find("data error detected by Fletcher32 checksum") != std::string::npos;
      ++refused;
    }
  }
  EXPECT_GT(refused, harmless) << refused << " refused, " << harmless << " harmless";
  EXPECT_TRUE(metadata_checksum);
  EXPECT_TRUE(data_checksum);
}

// Truncation (a partial copy, a full disk): refused before libhdf5 reads, naming both sizes.
TEST(Hdf5File, RefusesATruncatedFile) {
  ScratchDir dir;
  const auto file = dir / "small.h5";
  write_small_file(file);
  const std::string intact = bytes_of(file);
  for (const std::size_t kept : {intact.size() - 1, intact.size() / 2, std::size_t{100}}) {
    overwrite(file, intact.substr(0, kept));
    const auto message = error_of([&] { Hdf5File(file, Hdf5File::Access::ReadOnly); });
    EXPECT_NE(message.find("truncated: the file has " + std::to_string(kept) +
                           " bytes, its superblock records " + std::to_string(intact.size())),
              std::string::npos)
        << message;
  }
  for (const std::size_t kept : {std::size_t{0}, std::size_t{8}, std::size_t{30}}) {
    overwrite(file, intact.substr(0, kept));
    const auto message = error_of([&] { Hdf5File(file, Hdf5File::Access::ReadOnly); });
    EXPECT_NE(message.find(kept < 9 ? "no HDF5 signature" : "less than its superblock"), std::string::npos)
        << kept << ": " << message;
  }
}

// A run killed while writing leaves its file marked open for writing; the reader says so rather
// than read a state that may be half written. The child writes and exits without closing.
TEST(Hdf5File, RefusesAFileItsWriterDidNotClose) {
  ScratchDir dir;
  const auto file = dir / "killed.h5";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    Hdf5File out(file, Hdf5File::Access::Create);
    out.write("/a/doubles", std::vector<double>{1.0, 2.0});
    out.flush();
    _exit(0);  // no destructor, no close: as a SIGKILL leaves it
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  const auto message = error_of([&] { Hdf5File(file, Hdf5File::Access::ReadOnly); });
  EXPECT_NE(message.find("its writer has not closed it"), std::string::npos) << message;
}

// Files in HDF5's older formats, and objects liqdem does not write (a variable-length string in
// the global heap, data without Fletcher32, a contiguous dataset), as another tool writes them.
TEST(Hdf5File, RefusesWhatTheChecksummedFormatDoesNotCover) {
  ScratchDir dir;
  const auto old_format = dir / "old.h5";
  {
    const hid_t h5 = H5Fcreate(old_format.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    H5Fclose(h5);
  }
  const auto old = error_of([&] { Hdf5File(old_format, Hdf5File::Access::ReadOnly); });
  EXPECT_NE(old.find("superblock is version 0"), std::string::npos) << old;
  EXPECT_NE(old.find("run the case again"), std::string::npos) << old;

  const auto foreign = dir / "foreign.h5";
  {
    const hid_t access = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_libver_bounds(access, H5F_LIBVER_V110, H5F_LIBVER_V110);
    const hid_t h5 = H5Fcreate(foreign.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access);
    const hsize_t three = 3;
    const hid_t space = H5Screate_simple(1, &three, nullptr);
    const double values[3] = {1, 2, 3};
    const hid_t contiguous = H5Dcreate2(h5, "/contiguous", H5T_IEEE_F64LE, space, H5P_DEFAULT,
                                        H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(contiguous, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values);
    const hid_t create = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(create, 1, &three);
    const hid_t unchecked = H5Dcreate2(h5, "/unchecked", H5T_IEEE_F64LE, space, H5P_DEFAULT,
                                       create, H5P_DEFAULT);
    H5Dwrite(unchecked, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values);
    const hid_t text = H5Tcopy(H5T_C_S1);
    H5Tset_size(text, H5T_VARIABLE);
    const hid_t scalar = H5Screate(H5S_SCALAR);
    const hid_t attribute = H5Acreate2(h5, "note", text, scalar, H5P_DEFAULT, H5P_DEFAULT);
    const char* note = "edited";
    H5Awrite(attribute, text, &note);
    for (const hid_t id : {attribute}) H5Aclose(id);
    for (const hid_t id : {contiguous, unchecked}) H5Dclose(id);
    for (const hid_t id : {space, scalar}) H5Sclose(id);
    H5Tclose(text);
    H5Pclose(create);
    H5Pclose(access);
    H5Fclose(h5);
  }
  const Hdf5File in(foreign, Hdf5File::Access::ReadOnly);
  const auto contiguous = error_of([&] { (void)in.read<double>("/contiguous"); });
  EXPECT_NE(contiguous.find("not stored in checksummed chunks"), std::string::npos) << contiguous;
  const auto unchecked = error_of([&] { (void)in.read<double>("/unchecked"); });
  EXPECT_NE(unchecked.find("carry no Fletcher32 checksum"), std::string::npos) << unchecked;
  const auto vlen = error_of([&] { (void)in.attribute_string("/", "note"); });
  EXPECT_NE(vlen.find("'/@note'"), std::string::npos) << vlen;
  EXPECT_NE(vlen.find("a variable-length string, which liqdem does not write"), std::string::npos)
      << vlen;
}

// The daemon reads a running job's result while its writer holds the file open: libhdf5 shares
// the writer's open file, whose superblock on disk is marked open for writing and lags behind,
// so the superblock gate must not refuse it (web_view_browser's live page).
TEST(Hdf5File, ReadsAFileThisProcessIsStillWriting) {
  ScratchDir dir;
  const auto file = dir / "live.h5";
  Hdf5File writer(file, Hdf5File::Access::Create);
  writer.write_string("/case", "{\"name\": \"live\"}");
  writer.create_group("/series/pack");
  writer.set_attribute("/series/pack", "columns", std::string("height"));
  const Hdf5File reader(file, Hdf5File::Access::ReadOnly);
  EXPECT_EQ(reader.attribute_string("/series/pack", "columns"), "height");
  EXPECT_EQ(reader.read_string("/case"), "{\"name\": \"live\"}");
}

TEST(Hdf5File, ErrorsNameTheFileAndTheObjectAndPrintNothing) {
  ScratchDir dir;
  const auto file = dir / "errors.h5";
  const std::string name = file.string();
  {
    Hdf5File out(file, Hdf5File::Access::Create);
    out.write("/series/energy/time", std::vector<double>{1, 2});
  }
  Hdf5File f(file, Hdf5File::Access::ReadWrite);
  testing::internal::CaptureStderr();
  const std::string missing = error_of([&] { (void)f.read<double>("/series/energy/value"); });
  const std::string duplicate = error_of([&] { f.write("/series/energy/time", std::vector<double>{}); });
  const std::string wrong_type = error_of([&] { (void)f.read<std::uint8_t>("/series/energy/time"); });
  const std::string not_vectors = error_of([&] { (void)f.read_vec3("/series/energy/time"); });
  const std::string no_attribute = error_of([&] { (void)f.attribute_double("/series", "dt"); });
  const std::string no_file = error_of([&] { Hdf5File(dir / "absent.h5", Hdf5File::Access::ReadOnly); });
  std::ofstream(dir / "text.h5") << "not an HDF5 file\n";
  const std::string not_hdf5 = error_of([&] { Hdf5File(dir / "text.h5", Hdf5File::Access::ReadOnly); });
  std::string on_thread;
  std::thread([&] { on_thread = error_of([&] { (void)f.dims("/on/another/thread"); }); }).join();
  const std::string printed = testing::internal::GetCapturedStderr();

  for (const auto& message : {missing, duplicate, wrong_type, not_vectors, no_attribute, on_thread})
    EXPECT_NE(message.find(name), std::string::npos) << message;
  EXPECT_NE(missing.find("'/series/energy/value'"), std::string::npos) << missing;
  EXPECT_NE(duplicate.find("'/series/energy/time'"), std::string::npos) << duplicate;
  EXPECT_NE(duplicate.find("already exists"), std::string::npos) << duplicate;
  EXPECT_NE(wrong_type.find("holds float64"), std::string::npos) << wrong_type;
  EXPECT_NE(not_vectors.find("(2)"), std::string::npos) << not_vectors;
  EXPECT_NE(no_attribute.find("'/series@dt'"), std::string::npos) << no_attribute;
  EXPECT_NE(no_file.find((dir / "absent.h5").string()), std::string::npos) << no_file;
  EXPECT_NE(not_hdf5.find((dir / "text.h5").string()), std::string::npos) << not_hdf5;
  EXPECT_NE(on_thread.find("'/on/another/thread'"), std::string::npos) << on_thread;
  EXPECT_EQ(printed, "") << "HDF5 printed its error stack";
}

}  // namespace
}  // namespace liqdem
