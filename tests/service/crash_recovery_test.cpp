// The daemon as a separate process (liqdemd_main in a forked child, the scripted runner in
// place of the core): kill -9 while jobs run, SIGTERM, and restart on the same data.
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "server/queue/JobQueue.hpp"
#include "tests/service/ScriptedCaseRunner.hpp"
#include "tests/service/ServiceTestSupport.hpp"

namespace liqdem::service {
namespace {

using namespace testing;

struct RunLog {
  std::map<std::string, std::vector<std::string>> start_pids;
  std::map<std::string, std::vector<std::string>> end_pids;
};

RunLog read_run_log(const std::filesystem::path& file) {
  RunLog log;
  std::ifstream in(file);
  std::string event, tag, pid;
  while (in >> event >> tag >> pid) (event == "start" ? log.start_pids : log.end_pids)[tag].push_back(pid);
  return log;
}

class DaemonProcessTest : public ::testing::Test {
 protected:
  std::unique_ptr<DaemonProcess> launch() {
    const auto run_log = run_log_.string();
    return std::make_unique<DaemonProcess>(
        std::vector<std::string>{"--port", "0", "--data", data_.string(), "--workers", "2"},
        [run_log](const DaemonConfig&) { return std::make_unique<ScriptedCaseRunner>(run_log); });
  }

  TemporaryFolder folder_;
  std::filesystem::path data_ = folder_.path() / "data";
  std::filesystem::path run_log_ = folder_.path() / "runs.log";
};

TEST_F(DaemonProcessTest, KillDashNineWhileJobsRunThenRestartLosesNothingAndDoublesNothing) {
  constexpr int kJobs = 6;
  std::vector<JobId> ids;
  std::set<JobId> killed_mid_run;
  {
    auto daemon = launch();
    httplib::Client client("127.0.0.1", daemon->port());
    // 40 steps of 20 ms: progress reports at about 0.03, 0.34, 0.65 and 0.96 of a run.
    for (int i = 0; i < kJobs; ++i) {
      ids.push_back(submit_ok(client, scripted_case(40, 20, "job" + std::to_string(i + 1))));
    }
    // Kill while both workers are mid-run (no run near its end, where "finished but not yet
    // recorded" would make a legitimate second run).
    ASSERT_TRUE(wait_until([&] {
      const auto running = get_json(client, "/v1/jobs?state=running").body.at("jobs");
      if (running.size() != 2) return false;
      for (const auto& job : running) {
        const double progress = job.at("progress");
        if (progress < 0.2 || progress > 0.7) return false;
      }
      for (const auto& job : running) killed_mid_run.insert(job.at("id").get<JobId>());
      return true;
    }));
    daemon->signal(SIGKILL);
    const int status = daemon->wait_exit();
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  }
  {
    JobQueue queue(data_ / "jobs.sqlite");
    EXPECT_EQ(queue.count(JobState::running), 2) << "the kill left two jobs marked running";
  }

  auto daemon = launch();
  httplib::Client client("127.0.0.1", daemon->port());
  ASSERT_TRUE(wait_until(
      [&] { return get_json(client, "/v1/jobs?state=succeeded").body.at("total") == kJobs; },
      std::chrono::seconds(15)));
  const auto log = read_run_log(run_log_);
  for (const auto id : ids) {
    const auto job = get_json(client, "/v1/jobs/" + std::to_string(id)).body;
    const auto tag = "job" + std::to_string(id);
    EXPECT_EQ(job.at("state"), "succeeded");
    const bool killed = killed_mid_run.count(id) == 1;
    EXPECT_EQ(job.at("attempts"), killed ? 2 : 1) << tag;
    ASSERT_EQ(log.end_pids.count(tag), 1u) << tag << " never finished a run";
    EXPECT_EQ(log.end_pids.at(tag).size(), 1u) << tag << " finished more than once";
    const auto& starts = log.start_pids.at(tag);
    ASSERT_EQ(starts.size(), killed ? 2u : 1u) << tag;
    if (killed) {
      EXPECT_NE(starts[0], starts[1]) << "the rerun is the restarted daemon's";
    }
  }
}

TEST_F(DaemonProcessTest, SigtermExitsZeroAndPutsRunningJobsBackInTheQueue) {
  JobId a = 0, b = 0, c = 0;
  {
    auto daemon = launch();
    httplib::Client client("127.0.0.1", daemon->port());
    a = submit_ok(client, scripted_case(100, 20, "a"));
    b = submit_ok(client, scripted_case(5, 2, "b"));
    c = submit_ok(client, scripted_case(100, 20, "c"));
    ASSERT_TRUE(wait_until([&] {
      return job_state(client, b) == "succeeded" && job_state(client, a) == "running" &&
             job_state(client, c) == "running";
    }));
    daemon->signal(SIGTERM);
    const int status = daemon->wait_exit(std::chrono::seconds(5));
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0);
  }
  {
    JobQueue queue(data_ / "jobs.sqlite");
    EXPECT_EQ(queue.count(JobState::running), 0);
    EXPECT_EQ(queue.find(a)->state, JobState::queued);
    EXPECT_EQ(queue.find(b)->state, JobState::succeeded);
    EXPECT_EQ(queue.find(c)->state, JobState::queued);
  }
}

TEST(DaemonMain, BadFlagsAndSettingsExitWithTwo) {
  const auto never_runs = [](const DaemonConfig&) -> std::unique_ptr<CaseRunner> {
    throw std::logic_error("no runner is made for bad settings");
  };
  const char* workers[] = {"liqdemd", "--workers", "0"};
  EXPECT_EQ(liqdemd_main(3, workers, never_runs), 2);
  const char* listen[] = {"liqdemd", "--listen", "0.0.0.0"};
  EXPECT_EQ(liqdemd_main(3, listen, never_runs), 2);
  const char* unknown[] = {"liqdemd", "--colour", "red"};
  EXPECT_EQ(liqdemd_main(3, unknown, never_runs), 2);
}

}  // namespace
}  // namespace liqdem::service
