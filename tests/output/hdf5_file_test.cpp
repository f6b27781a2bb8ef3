#include "core/output/Hdf5File.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <thread>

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
    const hid_t h5 = H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t shape[1] = {hsize_t{1} << 30};
    const hsize_t chunk[1] = {1024};
    const hid_t space = H5Screate_simple(1, shape, nullptr);
    const hid_t create = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(create, 1, chunk);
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

// libhdf5 sizes a variable-length string's conversion buffer from the element's stored length
// before reading it (fuzz/regressions/result/hdf5-shape-claims-gigabytes asked for 2 GB): a
// stored length beyond the file is refused before H5Dread.
TEST(Hdf5File, RefusesAStringWhoseStoredLengthExceedsTheFile) {
  ScratchDir dir;
  const auto file = dir / "string.h5";
  {
    Hdf5File out(file, Hdf5File::Access::Create);
    out.write_string("/case", "{\"name\": \"x\"}");
  }
  EXPECT_EQ(Hdf5File(file, Hdf5File::Access::ReadOnly).read_string("/case"), "{\"name\": \"x\"}");
  haddr_t offset = HADDR_UNDEF;
  {
    const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t dataset = H5Dopen2(h5, "/case", H5P_DEFAULT);
    offset = H5Dget_offset(dataset);
    H5Dclose(dataset);
    H5Fclose(h5);
  }
  ASSERT_NE(offset, HADDR_UNDEF);
  {
    std::fstream damage(file, std::ios::in | std::ios::out | std::ios::binary);
    damage.seekp(static_cast<std::streamoff>(offset));
    const unsigned char length[4] = {0x08, 0x00, 0x00, 0x7b};  // about 2 GB
    damage.write(reinterpret_cast<const char*>(length), sizeof length);
  }
  const Hdf5File reader(file, Hdf5File::Access::ReadOnly);
  const auto message = error_of([&] { reader.read_string("/case"); });
  EXPECT_NE(message.find("/case"), std::string::npos) << message;
  EXPECT_NE(message.find("exceeds the file's"), std::string::npos) << message;
}

// The offset of the first global heap collection's free-space object (index 0) in a file,
// walking the collection as the format lays it out: "GCOL", version, reserved, size (8), then
// objects of index (2), references (2), reserved (4), size (8) and data padded to 8 bytes.
std::streamoff free_space_object(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto collection = bytes.find("GCOL");
  if (collection == std::string::npos) return -1;
  const auto u64 = [&](std::size_t at) {
    std::uint64_t v = 0;
    for (int i = 7; i >= 0; --i) v = v << 8 | static_cast<unsigned char>(bytes[at + i]);
    return v;
  };
  const std::size_t end = collection + u64(collection + 8);
  for (std::size_t at = collection + 16; at + 16 <= end;) {
    const unsigned index = static_cast<unsigned char>(bytes[at]) | static_cast<unsigned char>(bytes[at + 1]) << 8;
    if (index == 0) return static_cast<std::streamoff>(at);
    at += 16 + (u64(at + 8) + 7) / 8 * 8;
  }
  return -1;
}

// libhdf5 1.10 loops forever on a global heap collection whose free-space object has size 0
// (a fuzzed file hung H5Aread; fuzz/regressions/result/hdf5-heap-free-space-of-size-zero). The
// reader walks the collection first and refuses it, for an attribute and for a dataset.
TEST(Hdf5File, RefusesAStringWhoseGlobalHeapCollectionWouldMakeLibhdf5Loop) {
  ScratchDir dir;
  const auto file = dir / "heap.h5";
  {
    Hdf5File out(file, Hdf5File::Access::Create);
    out.write_string("/case", "{}");
    out.create_group("/series");
    out.set_attribute("/series", "columns", std::string("time,energy"));
  }
  {
    const Hdf5File intact(file, Hdf5File::Access::ReadOnly);
    EXPECT_EQ(intact.attribute_string("/series", "columns"), "time,energy");
    EXPECT_EQ(intact.read_string("/case"), "{}");
  }
  const auto free_space = free_space_object(file);
  ASSERT_GT(free_space, 0);
  {
    std::fstream damage(file, std::ios::in | std::ios::out | std::ios::binary);
    damage.seekp(free_space + 8);
    const char zero_size[8] = {};
    damage.write(zero_size, sizeof zero_size);
  }
  const Hdf5File reader(file, Hdf5File::Access::ReadOnly);
  const auto attribute = error_of([&] { reader.attribute_string("/series", "columns"); });
  EXPECT_NE(attribute.find("'/series@columns'"), std::string::npos) << attribute;
  EXPECT_NE(attribute.find("is empty"), std::string::npos) << attribute;
  const auto dataset = error_of([&] { reader.read_string("/case"); });
  EXPECT_NE(dataset.find("'/case'"), std::string::npos) << dataset;
  EXPECT_NE(dataset.find("is empty"), std::string::npos) << dataset;
}

// An attribute's stored length that disagrees with its heap object would have libhdf5 allocate
// the length and copy the object into it; both directions are refused.
TEST(Hdf5File, RefusesAnAttributeStringWhoseStoredLengthIsNotItsHeapObjects) {
  ScratchDir dir;
  const auto file = dir / "length.h5";
  const std::string units = "m/s^2 unique-marker";
  {
    Hdf5File out(file, Hdf5File::Access::Create);
    out.create_group("/g");
    out.set_attribute("/g", "units", units);
  }
  std::ifstream in(file, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // The attribute message's element (length, collection address, index) follows its name;
  // the length is the first little-endian uint32 after "units" equal to the string's length.
  std::size_t at = bytes.find(std::string("units\0", 6));
  ASSERT_NE(at, std::string::npos);
  const unsigned char length[4] = {static_cast<unsigned char>(units.size()), 0, 0, 0};
  at = bytes.find(std::string(reinterpret_cast<const char*>(length), 4), at);
  ASSERT_NE(at, std::string::npos);
  for (const unsigned char claimed : {std::uint8_t{1}, std::uint8_t{200}}) {
    {
      std::fstream damage(file, std::ios::in | std::ios::out | std::ios::binary);
      damage.seekp(static_cast<std::streamoff>(at));
      damage.put(static_cast<char>(claimed));
    }
    const Hdf5File reader(file, Hdf5File::Access::ReadOnly);
    const auto message = error_of([&] { reader.attribute_string("/g", "units"); });
    EXPECT_NE(message.find("'/g@units'"), std::string::npos) << message;
    EXPECT_NE(message.find("stored length of " + std::to_string(claimed) +
                           " bytes does not match its global heap object of " +
                           std::to_string(units.size())),
              std::string::npos)
        << message;
  }
}

// The daemon reads a running job's result while its writer holds the file open: libhdf5 shares
// the writer's metadata, which is not on disk yet, so the stored-bytes checks must not refuse it
// (web_view_browser's live page answered 500 until they stood aside for such a file).
TEST(Hdf5File, ReadsTheStringsOfAFileThisProcessIsStillWriting) {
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
