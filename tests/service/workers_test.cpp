// Worker threads of a real in-process daemon: every job runs exactly once, cancellation,
// failures, chains of jobs, and graceful stop.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "server/Daemon.hpp"
#include "server/queue/JobQueue.hpp"
#include "tests/service/ScriptedCaseRunner.hpp"
#include "tests/service/ServiceTestSupport.hpp"

namespace liqdem::service {
namespace {

using namespace testing;
using Clock = std::chrono::steady_clock;

class Workers : public ::testing::Test {
 protected:
  void start(int workers) {
    config_ = loopback_config(folder_.path() / "data", workers);
    daemon_ = std::make_unique<Daemon>(config_, runner_);
    client_ = std::make_unique<httplib::Client>("127.0.0.1", daemon_->port());
  }
  nlohmann::json job(JobId id) { return get_json(*client_, "/v1/jobs/" + std::to_string(id)).body; }
  bool wait_for_state(JobId id, const std::string& state,
                      std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
    return wait_until([&] { return job(id).at("state") == state; }, timeout);
  }

  TemporaryFolder folder_;
  ScriptedCaseRunner runner_;
  DaemonConfig config_;
  std::unique_ptr<Daemon> daemon_;
  std::unique_ptr<httplib::Client> client_;
};

TEST_F(Workers, ManyJobsOnSeveralWorkersEachRunExactlyOnce) {
  constexpr int kWorkers = 4;
  constexpr int kJobs = 40;
  start(kWorkers);
  std::vector<JobId> ids;
  for (int i = 0; i < kJobs; ++i) {
    ids.push_back(submit_ok(*client_, scripted_case(5, 4, "job" + std::to_string(i))));
  }
  ASSERT_TRUE(wait_until([&] {
    return get_json(*client_, "/v1/jobs?state=succeeded").body.at("total") == kJobs;
  }));
  for (int i = 0; i < kJobs; ++i) {
    const auto tag = "job" + std::to_string(i);
    EXPECT_EQ(runner_.started_runs(tag), 1) << tag;
    EXPECT_EQ(runner_.completed_runs(tag), 1) << tag;
    EXPECT_EQ(job(ids[i]).at("attempts"), 1);
  }
  EXPECT_LE(runner_.max_concurrent_runs(), kWorkers);
  EXPECT_GE(runner_.max_concurrent_runs(), 2) << "the workers ran jobs side by side";
}

TEST_F(Workers, CancelOfAQueuedJobTakesEffectAtOnceAndItNeverRuns) {
  start(1);
  const auto blocker = submit_ok(*client_, scripted_case(300, 10, "blocker"));
  const auto queued = submit_ok(*client_, scripted_case(1, 1, "queued"));
  ASSERT_TRUE(wait_for_state(blocker, "running"));
  const auto cancelled = post_json(*client_, "/v1/jobs/" + std::to_string(queued) + "/cancel", {});
  EXPECT_EQ(cancelled.status, 200);
  EXPECT_EQ(cancelled.body.at("state"), "cancelled");
  post_json(*client_, "/v1/jobs/" + std::to_string(blocker) + "/cancel", {});
  ASSERT_TRUE(wait_for_state(blocker, "cancelled"));
  // The only worker is free now; give it time to (wrongly) pick the cancelled job.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(runner_.started_runs("queued"), 0);
  EXPECT_EQ(post_json(*client_, "/v1/jobs/" + std::to_string(queued) + "/cancel", {}).status, 409);
}

TEST_F(Workers, CancelOfARunningJobStopsItWithinOneSecond) {
  start(1);
  const auto id = submit_ok(*client_, scripted_case(1000, 10, "long"));
  ASSERT_TRUE(wait_for_state(id, "running"));
  const auto asked = Clock::now();
  const auto response = post_json(*client_, "/v1/jobs/" + std::to_string(id) + "/cancel", {});
  EXPECT_EQ(response.status, 202);
  EXPECT_EQ(response.body.at("cancel_requested"), true);
  ASSERT_TRUE(wait_for_state(id, "cancelled", std::chrono::seconds(1)));
  const auto took = std::chrono::duration<double>(Clock::now() - asked).count();
  EXPECT_LT(took, 1.0);
  EXPECT_EQ(runner_.completed_runs("long"), 0);
  EXPECT_EQ(get_json(*client_, "/v1/jobs/" + std::to_string(id) + "/result").status, 409);
  EXPECT_FALSE(std::filesystem::exists(config_.data_dir / "results" / "running" /
                                       (std::to_string(id) + ".h5")))
      << "a cancelled run leaves nothing behind";
}

TEST_F(Workers, AFailingRunEndsFailedWithItsMessage) {
  start(1);
  auto case_json = scripted_case(10, 1);
  case_json["test"]["fail_at_step"] = 3;
  const auto id = submit_ok(*client_, case_json);
  ASSERT_TRUE(wait_for_state(id, "failed"));
  EXPECT_EQ(job(id).at("error"), "scripted failure at step 3");
  EXPECT_EQ(get_json(*client_, "/v1/jobs/" + std::to_string(id) + "/result").status, 409);
}

TEST_F(Workers, AChainedJobWaitsAndStartsFromTheEarlierJobsResult) {
  start(2);
  const auto packing = submit_ok(*client_, scripted_case(30, 10, "packing"));
  auto shear_case = scripted_case(2, 1, "shear");
  shear_case["start_from"] = {{"job", std::to_string(packing)}};
  const auto shear = submit_ok(*client_, shear_case);
  ASSERT_TRUE(wait_for_state(packing, "running"));
  // Two workers, one idle: the shear job still waits for the packing job.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(job(shear).at("state"), "queued");
  EXPECT_EQ(job(shear).at("depends_on"), packing);
  ASSERT_TRUE(wait_for_state(shear, "succeeded"));

  const auto packing_result = client_->Get(("/v1/jobs/" + std::to_string(packing) + "/result").c_str());
  const auto shear_result = client_->Get(("/v1/jobs/" + std::to_string(shear) + "/result").c_str());
  ASSERT_TRUE(packing_result && shear_result);
  EXPECT_EQ(nlohmann::json::parse(shear_result->body).at("start_from"), packing_result->body);
}

TEST_F(Workers, AChainedJobFailsWithTheReasonWhenItsStartFails) {
  start(2);
  auto packing_case = scripted_case(5, 2);
  packing_case["test"]["fail_at_step"] = 2;
  const auto packing = submit_ok(*client_, packing_case);
  auto shear_case = scripted_case(1, 1, "shear");
  shear_case["start_from"] = {{"job", std::to_string(packing)}};
  const auto shear = submit_ok(*client_, shear_case);
  ASSERT_TRUE(wait_for_state(shear, "failed"));
  EXPECT_EQ(job(shear).at("error"), "starts from job " + std::to_string(packing) + ", which failed");
  EXPECT_EQ(runner_.started_runs("shear"), 0);
}

TEST_F(Workers, StopRequeuesRunningJobsAndARestartFinishesThem) {
  start(2);
  const auto a = submit_ok(*client_, scripted_case(100, 20, "a"));
  const auto b = submit_ok(*client_, scripted_case(100, 20, "b"));
  ASSERT_TRUE(wait_until([&] { return job(a).at("state") == "running" && job(b).at("state") == "running"; }));
  const auto asked = Clock::now();
  daemon_->stop();
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - asked).count(), 3.0);
  {
    JobQueue queue(config_.data_dir / "jobs.sqlite");
    EXPECT_EQ(queue.find(a)->state, JobState::queued);
    EXPECT_EQ(queue.find(b)->state, JobState::queued);
    EXPECT_EQ(queue.find(a)->progress, 0.0);
  }
  daemon_.reset();
  // A new daemon on the same data runs both again from the start (2 s each, side by side).
  start(2);
  ASSERT_TRUE(wait_for_state(a, "succeeded", std::chrono::seconds(15)));
  ASSERT_TRUE(wait_for_state(b, "succeeded", std::chrono::seconds(15)));
  EXPECT_EQ(job(a).at("attempts"), 2);
  EXPECT_EQ(runner_.completed_runs("a"), 1);
  EXPECT_EQ(runner_.started_runs("a"), 2);
}

TEST_F(Workers, StartUpDeletesWhatCutOffRunsLeftInRunning) {
  const auto running = folder_.path() / "data" / "results" / "running";
  std::filesystem::create_directories(running);
  std::ofstream(running / "7.h5") << "cut off";
  std::ofstream(running / "7.xmf") << "7.h5";
  start(1);
  EXPECT_TRUE(std::filesystem::is_empty(running));
}

TEST_F(Workers, ASecondDaemonOnTheSameDataFolderIsRefused) {
  start(1);
  try {
    Daemon second(config_, runner_);
    FAIL() << "two daemons share one data folder";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("in use by another liqdemd"), std::string::npos)
        << error.what();
  }
  EXPECT_EQ(get_json(*client_, "/v1/health").status, 200);
}

}  // namespace
}  // namespace liqdem::service
