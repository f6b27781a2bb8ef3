// liqdemd's settings: flags, the JSON config file, and the checks made before starting.
#include <fstream>

#include <gtest/gtest.h>

#include "server/DaemonConfig.hpp"
#include "tests/service/ServiceTestSupport.hpp"

namespace liqdem::service {
namespace {

DaemonConfig parse(std::vector<std::string> args) {
  CLI::App app;
  DaemonCommandLine command_line(app);
  args.insert(args.begin(), "liqdemd");
  std::vector<const char*> argv;
  for (const auto& arg : args) argv.push_back(arg.c_str());
  app.parse(static_cast<int>(argv.size()), argv.data());
  return command_line.finish();
}

std::string write_config(const testing::TemporaryFolder& folder, const nlohmann::json& settings) {
  const auto file = folder.path() / "liqdemd.json";
  std::ofstream(file) << settings.dump();
  return file.string();
}

TEST(DaemonConfig, DefaultsListenOnLoopbackWithDatabaseInTheDataFolder) {
  const auto config = parse({});
  EXPECT_EQ(config.listen, "127.0.0.1");
  EXPECT_EQ(database_file(config), std::filesystem::path("liqdem-data") / "jobs.sqlite");
  EXPECT_EQ(config.workers, 1);
}

TEST(DaemonConfig, FileSetsEverySettingAndTheCommandLineWins) {
  testing::TemporaryFolder folder;
  const auto file = write_config(folder, {{"workers", 3},
                                          {"port", 9999},
                                          {"max-body-bytes", 2048},
                                          {"data", "/tmp/somewhere"},
                                          {"db", "/tmp/jobs.db"},
                                          {"threads-per-job", 2},
                                          {"max-particles", 1000},
                                          {"max-attempts", 5},
                                          {"listen", "127.0.0.2"},
                                          {"token", "t"}});
  const auto config = parse({"--config", file, "--port", "1234"});
  EXPECT_EQ(config.workers, 3);
  EXPECT_EQ(config.port, 1234);
  EXPECT_EQ(config.max_body_bytes, 2048u);
  EXPECT_EQ(config.data_dir, "/tmp/somewhere");
  EXPECT_EQ(database_file(config), "/tmp/jobs.db");
  EXPECT_EQ(threads_per_job(config), 2);
  EXPECT_EQ(config.max_particles, 1000u);
  EXPECT_EQ(config.max_attempts, 5);
  EXPECT_EQ(config.listen, "127.0.0.2");
  EXPECT_EQ(config.token, "t");
}

TEST(DaemonConfig, FileWithUnknownKeyOrWrongTypeIsRefusedNamingTheKey) {
  testing::TemporaryFolder folder;
  try {
    parse({"--config", write_config(folder, {{"wokers", 3}})});
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("wokers: unknown setting"), std::string::npos);
  }
  try {
    parse({"--config", write_config(folder, {{"workers", "three"}})});
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("workers: expected a number"), std::string::npos);
  }
}

TEST(DaemonConfig, ListeningBeyondLoopbackNeedsAToken) {
  EXPECT_THROW(parse({"--listen", "0.0.0.0"}), std::invalid_argument);
  EXPECT_EQ(parse({"--listen", "0.0.0.0", "--token", "t"}).listen, "0.0.0.0");
}

TEST(DaemonConfig, OutOfRangeValuesAreRefused) {
  EXPECT_THROW(parse({"--workers", "0"}), std::invalid_argument);
  EXPECT_THROW(parse({"--port", "70000"}), std::invalid_argument);
  EXPECT_THROW(parse({"--max-body-bytes", "10"}), std::invalid_argument);
  EXPECT_THROW(parse({"--max-attempts", "0"}), std::invalid_argument);
}

TEST(DaemonConfig, SlurmExecutorSettings) {
  EXPECT_EQ(parse({}).executor, "workers");
  const auto config = parse({"--executor", "slurm", "--workers", "5000", "--slurm-partition", "short",
                             "--slurm-account", "geo", "--slurm-time", "2:00:00",
                             "--slurm-cpus-per-job", "4", "--slurm-liqdem", "bin/liqdem"});
  EXPECT_EQ(config.executor, "slurm");
  EXPECT_EQ(config.workers, 5000) << "jobs in Slurm at once are not bounded by this machine";
  EXPECT_EQ(config.slurm_partition, "short");
  EXPECT_EQ(config.slurm_account, "geo");
  EXPECT_EQ(config.slurm_time, "2:00:00");
  EXPECT_EQ(config.slurm_cpus_per_job, 4);
  EXPECT_EQ(slurm_liqdem(config), std::filesystem::absolute("bin/liqdem"));
  const auto refusal = [](const std::vector<std::string>& args) {
    try {
      parse(args);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(refusal({"--executor", "pbs"}), "executor must be workers or slurm, got pbs");
  EXPECT_EQ(refusal({"--workers", "5000"}), "workers must be 1..256, got 5000");
  EXPECT_EQ(refusal({"--executor", "slurm", "--slurm-cpus-per-job", "0"}),
            "slurm-cpus-per-job must be 1..4096, got 0");
  EXPECT_EQ(parse({"--slurm-submit-tries", "3"}).slurm_submit_tries, 3);
  EXPECT_EQ(parse({}).slurm_submit_tries, 8);
  EXPECT_EQ(refusal({"--executor", "slurm", "--slurm-submit-tries", "0"}),
            "slurm-submit-tries must be 1..100, got 0");
}

TEST(DaemonConfig, LoopbackAddresses) {
  for (const auto* address : {"127.0.0.1", "127.4.5.6", "::1", "localhost"}) {
    EXPECT_TRUE(is_loopback_address(address)) << address;
  }
  for (const auto* address : {"0.0.0.0", "10.0.0.1", "::", "128.0.0.1", "example.org", ""}) {
    EXPECT_FALSE(is_loopback_address(address)) << address;
  }
}

}  // namespace
}  // namespace liqdem::service
