// The SQLite job queue on its own: life cycle, atomic claims across connections, recovery
// after a crash, dependencies and cancellation.
#include <algorithm>
#include <set>
#include <thread>

#include <gtest/gtest.h>

#include "server/queue/JobQueue.hpp"
#include "tests/service/ServiceTestSupport.hpp"

namespace liqdem::service {
namespace {

using testing::TemporaryFolder;

const nlohmann::json kCase{{"test", {{"steps", 1}}}};

TEST(JobQueue, UsesWriteAheadLogging) {
  TemporaryFolder folder;
  JobQueue queue(folder.path() / "jobs.sqlite");
  queue.submit(kCase, std::nullopt);
  EXPECT_TRUE(std::filesystem::exists(folder.path() / "jobs.sqlite-wal"));
}

TEST(JobQueue, JobGoesFromQueuedToRunningToSucceeded) {
  TemporaryFolder folder;
  JobQueue queue(folder.path() / "jobs.sqlite");
  const auto id = queue.submit(kCase, std::nullopt);
  EXPECT_EQ(queue.find(id)->state, JobState::queued);
  EXPECT_FALSE(queue.find(id)->created_at.empty());

  const auto claimed = queue.claim_next();
  ASSERT_TRUE(claimed);
  EXPECT_EQ(claimed->id, id);
  EXPECT_EQ(claimed->case_json, kCase);
  EXPECT_EQ(claimed->attempts, 1);
  EXPECT_EQ(queue.find(id)->state, JobState::running);
  EXPECT_FALSE(queue.claim_next()) << "a running job must not be claimed twice";

  RunProgress progress;
  progress.fraction = 0.5;
  progress.simulated_time = 2.5;
  progress.stage = "packing";
  progress.eta_seconds = 7;
  EXPECT_FALSE(queue.report_progress(id, progress));
  auto job = *queue.find(id);
  EXPECT_EQ(job.progress, 0.5);
  EXPECT_EQ(job.simulated_time, 2.5);
  EXPECT_EQ(job.stage, "packing");
  EXPECT_EQ(job.eta_seconds, 7.0);

  queue.finish_succeeded(id, RunSummary{1.5, 100, 2000.0, true, {}}, RunProgress{});
  job = *queue.find(id);
  EXPECT_EQ(job.state, JobState::succeeded);
  EXPECT_EQ(job.progress, 1.0);
  EXPECT_EQ(job.summary.at("steps"), 100);
  EXPECT_EQ(job.summary.at("liquefied"), true);
  EXPECT_FALSE(job.finished_at.empty());
}

TEST(JobQueue, ConcurrentClaimsFromSeparateConnectionsTakeEveryJobExactlyOnce) {
  TemporaryFolder folder;
  const auto db = folder.path() / "jobs.sqlite";
  constexpr int kJobs = 200;
  constexpr int kClaimers = 4;
  {
    JobQueue queue(db);
    for (int i = 0; i < kJobs; ++i) queue.submit(kCase, std::nullopt);
  }
  std::vector<std::vector<JobId>> claimed(kClaimers);
  std::vector<std::thread> claimers;
  for (int c = 0; c < kClaimers; ++c) {
    claimers.emplace_back([&, c] {
      JobQueue queue(db);  // one connection per thread, as separate processes would have
      while (auto job = queue.claim_next()) {
        claimed[c].push_back(job->id);
        queue.finish_succeeded(job->id, {}, {});
      }
    });
  }
  for (auto& claimer : claimers) claimer.join();
  std::multiset<JobId> all;
  for (const auto& ids : claimed) all.insert(ids.begin(), ids.end());
  EXPECT_EQ(all.size(), static_cast<std::size_t>(kJobs));
  for (JobId id = 1; id <= kJobs; ++id) EXPECT_EQ(all.count(id), 1u) << "job " << id;
  JobQueue queue(db);
  EXPECT_EQ(queue.count(JobState::succeeded), kJobs);
}

TEST(JobQueue, RecoveryRequeuesRunningJobsAndHonoursCancelRequests) {
  TemporaryFolder folder;
  JobQueue queue(folder.path() / "jobs.sqlite");
  const auto a = queue.submit(kCase, std::nullopt);
  const auto b = queue.submit(kCase, std::nullopt);
  const auto c = queue.submit(kCase, std::nullopt);
  queue.claim_next();
  queue.claim_next();
  EXPECT_EQ(queue.request_cancel(b), CancelOutcome::cancelling);

  const auto report = queue.recover_interrupted(3);
  EXPECT_EQ(report.requeued, 1);
  EXPECT_EQ(report.cancelled, 1);
  EXPECT_EQ(report.failed, 0);
  EXPECT_EQ(queue.find(a)->state, JobState::queued);
  EXPECT_EQ(queue.find(a)->attempts, 1);
  EXPECT_EQ(queue.find(b)->state, JobState::cancelled);
  EXPECT_EQ(queue.find(c)->state, JobState::queued);
  EXPECT_EQ(queue.claim_next()->attempts, 2) << "the requeued job runs again, first in line";
}

TEST(JobQueue, RecoveryFailsAJobInterruptedAsOftenAsAllowed) {
  TemporaryFolder folder;
  JobQueue queue(folder.path() / "jobs.sqlite");
  const auto id = queue.submit(kCase, std::nullopt);
  queue.claim_next();
  EXPECT_EQ(queue.recover_interrupted(2).requeued, 1);
  queue.claim_next();
  EXPECT_EQ(queue.recover_interrupted(2).failed, 1);
  const auto job = *queue.find(id);
  EXPECT_EQ(job.state, JobState::failed);
  EXPECT_NE(job.error.find("stopped without finishing it (a crash or kill, not a clean shutdown) 2 times"), std::string::npos) << job.error;
}

TEST(JobQueue, DependentJobWaitsUntilItsDependencySucceeded) {
  TemporaryFolder folder;
  JobQueue queue(folder.path() / "jobs.sqlite");
  const auto packing = queue.submit(kCase, std::nullopt);
  const auto shear = queue.submit(kCase, packing);
  EXPECT_EQ(queue.claim_next()->id, packing);
  EXPECT_FALSE(queue.claim_next()) << "the shear job must wait for the packing job";
  queue.finish_succeeded(packing, {}, {});
  const auto claimed = queue.claim_next();
  ASSERT_TRUE(claimed);
  EXPECT_EQ(claimed->id, shear);
  EXPECT_EQ(claimed->depends_on, packing);
}

TEST(JobQueue, ChainFailsTransitivelyWithTheReason) {
  TemporaryFolder folder;
  JobQueue queue(folder.path() / "jobs.sqlite");
  const auto a = queue.submit(kCase, std::nullopt);
  const auto b = queue.submit(kCase, a);
  const auto c = queue.submit(kCase, b);
  const auto d = queue.submit(kCase, std::nullopt);
  queue.claim_next();
  queue.finish_failed(a, "diverged");
  EXPECT_EQ(queue.find(a)->error, "diverged");
  EXPECT_EQ(queue.find(b)->state, JobState::failed);
  EXPECT_EQ(queue.find(b)->error, "starts from job " + std::to_string(a) + ", which failed");
  EXPECT_EQ(queue.find(c)->state, JobState::failed);
  EXPECT_EQ(queue.find(c)->error, "starts from job " + std::to_string(b) + ", which failed");
  EXPECT_EQ(queue.find(d)->state, JobState::queued);

  const auto e = queue.submit(kCase, a);
  EXPECT_EQ(queue.find(e)->state, JobState::failed) << "a job submitted after its start failed";
}

TEST(JobQueue, CancelOfQueuedRunningFinishedAndUnknownJobs) {
  TemporaryFolder folder;
  JobQueue queue(folder.path() / "jobs.sqlite");
  const auto running = queue.submit(kCase, std::nullopt);
  const auto queued = queue.submit(kCase, std::nullopt);
  const auto dependent = queue.submit(kCase, queued);
  queue.claim_next();

  EXPECT_EQ(queue.request_cancel(queued), CancelOutcome::cancelled);
  EXPECT_EQ(queue.find(queued)->state, JobState::cancelled);
  EXPECT_EQ(queue.find(dependent)->error,
            "starts from job " + std::to_string(queued) + ", which was cancelled");

  EXPECT_EQ(queue.request_cancel(running), CancelOutcome::cancelling);
  EXPECT_TRUE(queue.cancel_requested(running));
  EXPECT_TRUE(queue.report_progress(running, {})) << "progress reports carry the cancel request";
  queue.finish_cancelled(running);
  EXPECT_EQ(queue.find(running)->state, JobState::cancelled);

  EXPECT_EQ(queue.request_cancel(running), CancelOutcome::already_finished);
  EXPECT_EQ(queue.request_cancel(999), CancelOutcome::not_found);
}

TEST(JobQueue, ListFiltersByStateNewestFirstAndPages) {
  TemporaryFolder folder;
  JobQueue queue(folder.path() / "jobs.sqlite");
  for (int i = 0; i < 5; ++i) queue.submit(kCase, std::nullopt);
  queue.claim_next();  // job 1 runs
  const auto queued = queue.list(JobState::queued, 10, 0);
  ASSERT_EQ(queued.size(), 4u);
  EXPECT_EQ(queued.front().id, 5);
  EXPECT_EQ(queued.back().id, 2);
  const auto page = queue.list(std::nullopt, 2, 3);
  ASSERT_EQ(page.size(), 2u);
  EXPECT_EQ(page[0].id, 2);
  EXPECT_EQ(page[1].id, 1);
  EXPECT_EQ(queue.count(std::nullopt), 5);
  EXPECT_EQ(queue.count(JobState::running), 1);
  EXPECT_EQ(queue.count_by_state().at(JobState::queued), 4);
}

}  // namespace
}  // namespace liqdem::service
