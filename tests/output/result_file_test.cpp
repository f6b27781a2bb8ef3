#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <random>

#include "core/output/Hdf5File.hpp"
#include "core/output/ResultReader.hpp"
#include "core/output/ResultWriter.hpp"
#include "tests/output/ScratchDir.hpp"

namespace liqdem {
namespace {

using test::same_bits;
using test::ScratchDir;

// Particles with every field set to distinct, awkward values so a swapped or truncated field shows.
ParticleArrays random_particles(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto vec = [&] { return Vec3(u(rng), u(rng), u(rng)); };
  ParticleArrays p;
  for (std::size_t i = 0; i < n; ++i) {
    p.add(vec(), 1e-3 * (1.0 + 0.5 * u(rng)), 2650.0, vec());
    p.angular_velocity.back() = 100.0 * vec();
    p.force.back() = 1e-3 * vec();
    p.torque.back() = 1e-7 * vec();
    p.type.back() = static_cast<ParticleType>(i % 5);
    p.group.back() = (i % 3 == 0) ? static_cast<std::int32_t>(i % 2) : -1;
    if (p.type.back() == ParticleType::Base) p.inv_mass.back() = p.inv_inertia.back() = 0.0;
  }
  return p;
}

void expect_same_particles(const ParticleArrays& a, const ParticleArrays& b) {
  EXPECT_TRUE(same_bits(a.position, b.position));
  EXPECT_TRUE(same_bits(a.velocity, b.velocity));
  EXPECT_TRUE(same_bits(a.angular_velocity, b.angular_velocity));
  EXPECT_TRUE(same_bits(a.force, b.force));
  EXPECT_TRUE(same_bits(a.torque, b.torque));
  EXPECT_TRUE(same_bits(a.radius, b.radius));
  EXPECT_TRUE(same_bits(a.mass, b.mass));
  EXPECT_TRUE(same_bits(a.inv_mass, b.inv_mass));
  EXPECT_TRUE(same_bits(a.inv_inertia, b.inv_inertia));
  EXPECT_TRUE(same_bits(a.type, b.type));
  EXPECT_EQ(a.group, b.group);
}

TEST(ResultFile, SeriesAppendedInChunksReadBack) {
  ScratchDir dir;
  const auto file = dir / "series.h5";
  {
    ResultWriter out(file, {.series_chunk_rows = 4, .gzip_level = 3});
    out.write_case("{\"stages\": []}");
    out.declare_series("plate", {{"shear_stress", "Pa"}, {"ru", "1"}});
    out.declare_cell_series("pore_pressure", {{4, 4, 2}, {2, 4, 5}}, "Pa");
    for (int r = 0; r < 11; ++r) {  // 2 full chunks of 4, the rest written by close()
      const double t = 1e-4 * r;
      out.append_series("plate", t, std::vector<double>{1000.0 * r, 0.05 * r});
      out.append_cell_series("pore_pressure", t, std::vector<double>{10.0 * r, -10.0 * r});
      if (r == 5) out.flush();  // a partial chunk mid-run must not disturb the order
    }
    EXPECT_THROW(out.append_series("plate", 1.0, std::vector<double>{1.0}), std::invalid_argument);
    EXPECT_THROW(out.append_series("nothing", 1.0, std::vector<double>{1.0}), std::invalid_argument);
    EXPECT_THROW(out.declare_series("plate", {{"x", "m"}}), std::invalid_argument);
    EXPECT_THROW(out.declare_series("bad", {{"time", "s"}}), std::invalid_argument);
    EXPECT_THROW(out.declare_series("bad", {{"a,b", "m"}}), std::invalid_argument);
    EXPECT_THROW(out.declare_series("a//b", {{"x", "m"}}), std::invalid_argument);
    EXPECT_THROW(out.declare_series("a/../b", {{"x", "m"}}), std::invalid_argument);
    out.declare_series("shear/ru", {{"ru", "1"}});  // a stage's series nest under its name
    out.append_series("shear/ru", 0.0, std::vector<double>{0.5});
    out.close();
  }
  const ResultReader in(file);
  EXPECT_EQ(in.case_text(), "{\"stages\": []}");
  ASSERT_EQ(in.series_names(), (std::vector<std::string>{"plate", "shear/ru"}));
  EXPECT_EQ(in.series("shear/ru").columns[0].values, std::vector<double>{0.5});
  const auto plate = in.series("plate");
  ASSERT_EQ(plate.time.size(), 11u);
  ASSERT_EQ(plate.columns.size(), 2u);
  EXPECT_EQ(plate.columns[0].name, "shear_stress");
  EXPECT_EQ(plate.columns[0].units, "Pa");
  EXPECT_EQ(plate.columns[1].name, "ru");
  EXPECT_EQ(in.cell_series_names(), std::vector<std::string>{"pore_pressure"});
  const auto cells = in.cell_series("pore_pressure");
  EXPECT_EQ(cells.cells, (std::vector<CellIndex>{{4, 4, 2}, {2, 4, 5}}));
  EXPECT_EQ(cells.units, "Pa");
  ASSERT_EQ(cells.values.size(), 22u);
  for (int r = 0; r < 11; ++r) {
    EXPECT_EQ(plate.time[r], 1e-4 * r);
    EXPECT_EQ(plate.columns[0].values[r], 1000.0 * r);
    EXPECT_EQ(plate.columns[1].values[r], 0.05 * r);
    EXPECT_EQ(cells.time[r], 1e-4 * r);
    EXPECT_EQ(cells.values[2 * r], 10.0 * r);
    EXPECT_EQ(cells.values[2 * r + 1], -10.0 * r);
  }
  EXPECT_EQ(in.file().attribute_string("/series/plate/time", "units"), "s");
}

TEST(ResultFile, SnapshotAndFinalStateRoundTripBitForBit) {
  ScratchDir dir;
  const auto file = dir / "state.h5";
  const ParticleArrays particles = random_particles(257, 7);
  RestartState state;
  state.time = 0.123456789;
  state.step = 41152;
  state.particles = particles;
  state.arrays["contacts/pairs"] = {std::vector<std::int32_t>{0, 1, 0, 3, 9, -1}, 3, "1"};
  state.arrays["contacts/shear"] =
      StateArray::from_vectors({{1e-9, -2e-9, 0.0}, {0.0, 3e-10, -0.0}}, "m");
  state.arrays["water/pressure"] = {std::vector<double>{1.5e3, -2.0, 0.0}, 1, "Pa"};
  state.arrays["flags"] = {std::vector<std::uint8_t>{1, 0, 1}, 1, "1"};
  state.values = {{"plate_height", 0.0215}, {"cycles", std::int64_t{3}}, {"stage", std::string("shear")}};
  const std::vector<std::size_t> selection{5, 0, 256};
  {
    ResultWriter out(file);
    EXPECT_EQ(out.write_snapshot(0.01, particles), 0u);
    EXPECT_EQ(out.write_snapshot(0.02, particles, selection), 1u);
    RestartState first = state;
    first.step = 1;
    out.write_final_state(first);  // a checkpoint, replaced by the next call
    out.write_final_state(state);
    out.write_diagnostics({{"wall_time_s", 12.5}, {"steps", std::int64_t{41152}}});
    out.write_diagnostics({{"steps", std::int64_t{41153}}, {"note", std::string("ok")}});
    out.close();
  }
  const ResultReader in(file);
  ASSERT_EQ(in.snapshot_count(), 2u);
  const auto all = in.snapshot(0);
  EXPECT_EQ(all.time, 0.01);
  EXPECT_TRUE(same_bits(all.position, particles.position));
  EXPECT_TRUE(same_bits(all.velocity, particles.velocity));
  EXPECT_TRUE(same_bits(all.angular_velocity, particles.angular_velocity));
  EXPECT_TRUE(same_bits(all.radius, particles.radius));
  EXPECT_TRUE(same_bits(all.type, particles.type));
  EXPECT_TRUE(all.index.empty());
  const auto some = in.snapshot(1);
  EXPECT_EQ(some.index, (std::vector<std::int32_t>{5, 0, 256}));
  ASSERT_EQ(some.position.size(), 3u);
  for (std::size_t k = 0; k < selection.size(); ++k) {
    EXPECT_EQ(some.position[k], particles.position[selection[k]]);
    EXPECT_EQ(some.type[k], particles.type[selection[k]]);
  }

  ASSERT_TRUE(in.has_final_state());
  const RestartState back = in.final_state();
  EXPECT_EQ(back.time, state.time);
  EXPECT_EQ(back.step, state.step);
  expect_same_particles(back.particles, particles);
  EXPECT_EQ(back.arrays, state.arrays);
  EXPECT_TRUE(same_bits(back.array("contacts/shear").to_vectors("contacts/shear"),
                        state.array("contacts/shear").to_vectors("contacts/shear")));
  EXPECT_THROW((void)back.array("contacts/normal"), std::out_of_range);
  EXPECT_EQ(back.values, state.values);
  const auto diagnostics = in.diagnostics();
  EXPECT_EQ(diagnostics.at("wall_time_s"), AttributeValue(12.5));
  EXPECT_EQ(diagnostics.at("steps"), AttributeValue(std::int64_t{41153}));
  EXPECT_EQ(diagnostics.at("note"), AttributeValue(std::string("ok")));
}

TEST(ResultFile, InconsistentStatesAreRefusedNamingTheField) {
  ScratchDir dir;
  const auto file = dir / "bad.h5";
  {
    ResultWriter out(file);
    RestartState state;
    state.particles = random_particles(4, 1);
    state.particles.mass.pop_back();
    try {
      out.write_final_state(state);
      ADD_FAILURE() << "a short mass array was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("particles.mass has 3 entries"), std::string::npos)
          << e.what();
    }
    state.particles = random_particles(4, 1);
    state.arrays["contacts/shear"] = {std::vector<double>{1, 2, 3, 4}, 3, "m"};
    EXPECT_THROW(out.write_final_state(state), std::invalid_argument);
    EXPECT_THROW(out.write_snapshot(0.0, state.particles, std::vector<std::size_t>{4}),
                 std::invalid_argument);
    state.arrays.clear();
    out.write_final_state(state);
    out.close();
  }
  {  // a type code no ParticleType has, as a damaged or foreign file would hold
    Hdf5File edit(file, Hdf5File::Access::ReadWrite);
    edit.remove("/final/particles/type");
    edit.write("/final/particles/type", std::vector<std::uint8_t>{0, 1, 9, 2});
  }
  try {
    (void)ResultReader(file).final_state();
    ADD_FAILURE() << "type code 9 was accepted";
  } catch (const Hdf5Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(file.string()), std::string::npos) << message;
    EXPECT_NE(message.find("/final/particles/type"), std::string::npos) << message;
    EXPECT_NE(message.find("code 9 at particle 2"), std::string::npos) << message;
  }
}

// Damaged files the result fuzzer found, through the production reader, read as the fuzz target
// reads them: each is an Hdf5Error naming the file and why. All seven are mutations of results in
// the format liqdem wrote until 21 December 2026 (superblock version 0, no checksums), where they
// made libhdf5 ask for exabytes, loop, overrun a compact attribute table under H5Aiterate2, ask
// for 4 GiB converting a variable-length attribute and read past a contiguous snapshot; the
// superblock gate now refuses each before libhdf5 parses it (docs/fuzzing.md says which measure
// stops each kind of damage in the checksummed format).
TEST(ResultFile, DamagedFilesFoundByTheFuzzerAreErrors) {
  const auto saved = std::filesystem::path(LIQDEM_SOURCE_DIR) / "fuzz/regressions/result";
  for (const char* name : {"hdf5-continuation-length-exabytes", "hdf5-damaged-object-header",
                           "hdf5-heap-free-space-of-size-zero", "hdf5-shape-claims-gigabytes",
                           "hdf5-compact-attribute-table-overflow",
                           "hdf5-vlen-attribute-conversion-4-gib",
                           "hdf5-dataset-read-past-sieve-buffer"}) {
    std::string message = "no Hdf5Error";
    try {
      const ResultReader reader(saved / name);
      reader.case_text();
      for (const auto& series : reader.series_names()) reader.series(series);
      for (const auto& cells : reader.cell_series_names()) reader.cell_series(cells);
      for (std::size_t k = 0; k < reader.snapshot_count(); ++k) reader.snapshot(k);
      if (reader.has_final_state()) reader.final_state();
      reader.diagnostics();
    } catch (const Hdf5Error& e) {
      message = e.what();
    }
    EXPECT_NE(message.find((saved / name).string()), std::string::npos) << name << ": " << message;
    EXPECT_NE(message.find("cannot open the file: its HDF5 superblock is version 0"), std::string::npos)
        << name << ": " << message;
  }
}

// The standard HDF5 tool reads the file: h5dump prints our layout and values.
TEST(ResultFile, ReadableByH5dump) {
  if (std::system("command -v h5dump > /dev/null 2>&1") != 0) GTEST_SKIP() << "h5dump not installed";
  ScratchDir dir;
  const auto file = dir / "dump.h5";
  {
    ResultWriter out(file, {.series_chunk_rows = 2});
    out.write_case("{\"name\": \"dump\"}");
    out.declare_series("energy", {{"kinetic", "J"}});
    for (int r = 0; r < 3; ++r) out.append_series("energy", 0.5 * r, std::vector<double>{0.25 * r});
    out.write_snapshot(0.5, random_particles(3, 2));
    out.write_diagnostics({{"steps", std::int64_t{3}}});
    out.close();
  }
  const std::string command = "h5dump -d /series/energy/kinetic '" + file.string() + "' 2>&1";
  std::string printed;
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  char buffer[4096];
  while (const std::size_t n = fread(buffer, 1, sizeof buffer, pipe)) printed.append(buffer, n);
  EXPECT_EQ(pclose(pipe), 0) << printed;
  EXPECT_NE(printed.find("DATASET \"/series/energy/kinetic\""), std::string::npos) << printed;
  EXPECT_NE(printed.find("(0): 0, 0.25, 0.5"), std::string::npos) << printed;
  EXPECT_NE(printed.find("\"J\""), std::string::npos) << printed;
}

}  // namespace
}  // namespace liqdem
