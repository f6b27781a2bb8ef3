// The Slurm executor's parts that need no Slurm: running a program by its argument vector with a
// time limit, reading sbatch's and squeue's answers, the queue's record of Slurm jobs (schema 4),
// the in-process executor's refusal to take over jobs that run in Slurm, and the executor's state
// mapping against stand-in Slurm commands whose job states the test sets (completion, a node
// failure, cancel, re-attaching by name, a batch job's progress file, sbatch failing and its
// back-off). The executor against a real one-node Slurm is
// tests/slurm/slurm_end_to_end.sh.
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "core/run/RunProgressFile.hpp"
#include "server/workers/ChildProcess.hpp"
#include "server/workers/SlurmCommands.hpp"
#include "server/workers/SlurmExecutor.hpp"
#include "server/workers/WorkerPool.hpp"
#include "tests/service/ScriptedCaseRunner.hpp"
#include "tests/service/ServiceTestSupport.hpp"

namespace liqdem::service {
namespace {

using namespace std::chrono_literals;
using namespace testing;

const nlohmann::json kSlurmCase = {{"test", {{"steps", 1}}}};

TEST(ChildProcess, CollectsOutputAndExitStatusWithoutAShell) {
  const auto outcome = run_process({"sh", "-c", "echo out; echo err >&2; exit 3"}, 5s);
  EXPECT_EQ(outcome.exit_status, 3);
  EXPECT_EQ(outcome.out, "out\n");
  EXPECT_EQ(outcome.err, "err\n");
  EXPECT_FALSE(outcome.ok());
  EXPECT_EQ(outcome.describe(), "sh -c echo out; echo err >&2; exit 3: exited with 3: err");
  // An argument is one argument: no word splitting, no globbing.
  EXPECT_EQ(run_process({"echo", "a  *  b"}, 5s).out, "a  *  b\n");
}

TEST(ChildProcess, KillsAProgramThatOutlivesItsTimeLimit) {
  const auto start = std::chrono::steady_clock::now();
  const auto outcome = run_process({"sleep", "30"}, 200ms);
  EXPECT_TRUE(outcome.timed_out);
  EXPECT_FALSE(outcome.ok());
  EXPECT_LT(std::chrono::steady_clock::now() - start, 10s);
  EXPECT_NE(outcome.describe().find("no answer within its time limit"), std::string::npos);
}

TEST(ChildProcess, AMissingProgramIsAValueNamingIt) {
  const auto outcome = run_process({"liqdem-no-such-program"}, 5s);
  EXPECT_FALSE(outcome.ok());
  EXPECT_NE(outcome.failure.find("cannot run liqdem-no-such-program"), std::string::npos) << outcome.failure;
}

TEST(SlurmCommands, ReadsSbatchAndSqueueAnswers) {
  EXPECT_EQ(parse_sbatch_reply("123\n"), 123);
  EXPECT_EQ(parse_sbatch_reply("77;cluster\n"), 77);
  EXPECT_FALSE(parse_sbatch_reply("sbatch: error: Batch job submission failed\n"));
  EXPECT_FALSE(parse_sbatch_reply(""));
  const auto jobs = parse_job_lines(
      "12|liqdem-ab-1-1|RUNNING\n13|liqdem-ab-2-1|CANCELLED by 0\n14_3|array|PENDING\n"
      "13.batch|batch|CANCELLED\ngarbage\n");
  ASSERT_EQ(jobs.size(), 2u);
  EXPECT_EQ(jobs.at(12).name, "liqdem-ab-1-1");
  EXPECT_EQ(jobs.at(12).state, "RUNNING");
  EXPECT_EQ(jobs.at(13).state, "CANCELLED");
}

TEST(SlurmCommands, MapsSlurmStatesOntoTheJobsLife) {
  for (const auto* state : {"PENDING", "CONFIGURING", "RUNNING", "COMPLETING", "REQUEUED",
                            "SUSPENDED", "RESIZING", "REQUEUE_HOLD"}) {
    EXPECT_EQ(slurm_phase(state), SlurmPhase::active) << state;
  }
  EXPECT_EQ(slurm_phase("COMPLETED"), SlurmPhase::completed);
  EXPECT_EQ(slurm_phase("CANCELLED"), SlurmPhase::cancelled);
  for (const auto* state : {"FAILED", "TIMEOUT", "OUT_OF_MEMORY", "DEADLINE"}) {
    EXPECT_EQ(slurm_phase(state), SlurmPhase::failed) << state;
  }
  for (const auto* state : {"NODE_FAIL", "BOOT_FAIL", "PREEMPTED"}) {
    EXPECT_EQ(slurm_phase(state), SlurmPhase::lost) << state;
  }
}

TEST(SlurmQueue, RecordsEachAttemptsSlurmJobAndRequeuesACutOffOne) {
  TemporaryFolder folder;
  JobQueue queue(folder.path() / "jobs.sqlite");
  const auto id = queue.submit(kSlurmCase, std::nullopt);
  const auto claimed = queue.claim_next();
  ASSERT_TRUE(claimed);
  auto running = queue.running_attempts();
  ASSERT_EQ(running.size(), 1u);
  EXPECT_EQ(running[0].id, id);
  EXPECT_EQ(running[0].number, 1);
  EXPECT_FALSE(running[0].slurm_job_id);
  EXPECT_EQ(queue.count_running_in_slurm(), 0);
  queue.record_slurm_job(id, 1, 4242);
  EXPECT_EQ(queue.running_attempts().at(0).slurm_job_id, 4242);
  EXPECT_EQ(queue.count_running_in_slurm(), 1);

  EXPECT_TRUE(queue.end_crashed_attempt(id, 2, "Slurm job 4242 was cut off: NODE_FAIL"));
  EXPECT_EQ(queue.find(id)->state, JobState::queued);
  EXPECT_EQ(queue.count_running_in_slurm(), 0);
  ASSERT_TRUE(queue.claim_next());
  EXPECT_FALSE(queue.running_attempts().at(0).slurm_job_id) << "a new attempt, a new batch job";
  queue.record_slurm_job(id, 2, 4243);
  EXPECT_FALSE(queue.end_crashed_attempt(id, 2, "Slurm job 4243 was cut off: NODE_FAIL"));
  const auto job = *queue.find(id);
  EXPECT_EQ(job.state, JobState::failed);
  EXPECT_EQ(job.error, "Slurm job 4243 was cut off: NODE_FAIL; that is 2 attempts cut off, the "
                       "limit (--max-attempts), so it is not run again");
  EXPECT_EQ(queue.attempt_outcomes(id), (std::vector<std::string>{"crashed", "crashed"}));
}

TEST(SlurmQueue, TheInProcessExecutorRefusesJobsRunningInSlurm) {
  TemporaryFolder folder;
  JobQueue queue(folder.path() / "jobs.sqlite");
  const auto id = queue.submit(kSlurmCase, std::nullopt);
  queue.claim_next();
  queue.record_slurm_job(id, 1, 99);
  ScriptedCaseRunner runner;
  ResultFolder results(folder.path());
  WorkerPool pool(queue, runner, results, {});
  try {
    pool.recover(3);
    FAIL() << "recovered a job that runs in Slurm";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("1 jobs running as Slurm batch jobs"), std::string::npos)
        << error.what();
  }
  EXPECT_EQ(queue.find(id)->state, JobState::running) << "left for the Slurm executor";
}

TEST(SlurmQueue, AVersionThreeDatabaseGainsSlurmIdsAndKeepsItsRunningJob) {
  TemporaryFolder folder;
  const auto file = folder.path() / "jobs.sqlite";
  JobId id = 0;
  {
    JobQueue queue(file);
    id = queue.submit(kSlurmCase, std::nullopt);
    queue.claim_next();
  }
  {
    // Back to version 3 as a daemon before the Slurm executor left it.
    SqliteDatabase old(file, 1000ms);
    old.execute("ALTER TABLE attempts DROP COLUMN slurm_job_id; PRAGMA user_version=3;");
  }
  JobQueue queue(file);
  SqliteDatabase check(file, 1000ms);
  auto version = check.prepare("PRAGMA user_version");
  version.step();
  EXPECT_EQ(version.column_int(0), 4);
  const auto running = queue.running_attempts();
  ASSERT_EQ(running.size(), 1u);
  EXPECT_EQ(running[0].id, id);
  EXPECT_FALSE(running[0].slurm_job_id);
}

// Stand-ins for sbatch, squeue, sacct and scancel on PATH, keeping the jobs in a file of
// "id|name|state" lines that the test rewrites to move a job through Slurm's states. sbatch
// appends the time of every call to sbatch_calls; it fails as long as the test left failures in
// sbatch_failures, and "fails" once after taking the job (as an sbatch whose answer timed out)
// while the file reaches_slurm exists.
class FakeSlurm {
 public:
  explicit FakeSlurm(const std::filesystem::path& folder) : folder_(folder) {
    std::filesystem::create_directories(folder_);
    write("sbatch", R"sh(#!/bin/sh
for arg; do case $arg in --test-only) exit 0 ;; --job-name=*) name=${arg#--job-name=} ;; esac; done
date +%s.%N >> "$FAKE_SLURM/sbatch_calls"
failures=$(cat "$FAKE_SLURM/sbatch_failures" 2>/dev/null || echo 0)
if [ "$failures" -gt 0 ]; then
  echo $((failures - 1)) > "$FAKE_SLURM/sbatch_failures"
  echo "sbatch: error: Batch job submission failed: Unable to contact slurm controller (connect failure)" >&2
  exit 1
fi
n=$(( $(cat "$FAKE_SLURM/count" 2>/dev/null || echo 0) + 1 ))
echo $n > "$FAKE_SLURM/count"
echo "$n|$name|PENDING" >> "$FAKE_SLURM/jobs"
if [ -e "$FAKE_SLURM/reaches_slurm" ]; then
  rm "$FAKE_SLURM/reaches_slurm"
  echo "sbatch: error: Batch job submission failed: Socket timed out on send/recv operation" >&2
  exit 1
fi
echo $n
)sh");
    write("squeue", "#!/bin/sh\ncat \"$FAKE_SLURM/jobs\" 2>/dev/null; exit 0\n");
    write("sacct", "#!/bin/sh\necho 'Slurm accounting storage is disabled' >&2; exit 1\n");
    write("scancel", R"(#!/bin/sh
sed -i "s/^$1|\(.*\)|.*/$1|\1|CANCELLED/" "$FAKE_SLURM/jobs"
)");
    old_path_ = std::getenv("PATH");
    ::setenv("PATH", (folder_.string() + ":" + old_path_).c_str(), 1);
    ::setenv("FAKE_SLURM", folder_.c_str(), 1);
  }
  ~FakeSlurm() { ::setenv("PATH", old_path_.c_str(), 1); }
  std::string jobs() const { return read_text(folder_ / "jobs"); }
  int submissions() const { return std::atoi(read_text(folder_ / "count").c_str()); }
  // When sbatch was called (also when it failed), in seconds.
  std::vector<double> sbatch_calls() const {
    std::vector<double> times;
    std::istringstream lines(read_text(folder_ / "sbatch_calls"));
    for (double time = 0; lines >> time;) times.push_back(time);
    return times;
  }
  void fail_sbatch(int times) { std::ofstream(folder_ / "sbatch_failures") << times << "\n"; }
  void take_the_next_job_but_fail_sbatch() { std::ofstream(folder_ / "reaches_slurm") << "\n"; }
  void set_state(SlurmJobId id, const std::string& state) {
    auto jobs = parse_job_lines(this->jobs());
    jobs.at(id).state = state;
    std::string text;
    for (const auto& [job_id, job] : jobs) text += std::to_string(job_id) + "|" + job.name + "|" + job.state + "\n";
    std::ofstream(folder_ / "jobs") << text;
  }
  void add(SlurmJobId id, const std::string& name, const std::string& state) {
    std::ofstream(folder_ / "jobs", std::ios::app) << id << "|" << name << "|" << state << "\n";
  }

 private:
  void write(const std::string& name, const std::string& text) {
    std::ofstream(folder_ / name) << text;
    std::filesystem::permissions(folder_ / name, std::filesystem::perms::owner_all);
  }
  std::filesystem::path folder_;
  std::string old_path_;
};

class SlurmExecutorStates : public ::testing::Test {
 protected:
  static constexpr auto kPoll = 20ms;
  SlurmExecutorStates() : fake_(folder_.path() / "bin"), queue_(folder_.path() / "jobs.sqlite"),
                          results_(folder_.path() / "data") {}
  std::unique_ptr<SlurmExecutor> executor(int submit_tries = 8) {
    SlurmSettings settings;
    settings.liqdem = "/bin/true";
    settings.poll_interval = kPoll;
    settings.command_timeout = 5s;
    settings.submit_tries = submit_tries;
    auto executor = std::make_unique<SlurmExecutor>(queue_, results_, folder_.path() / "data", settings, 4);
    executor->recover(2);
    executor->start();
    return executor;
  }
  std::optional<SlurmJobId> slurm_id(JobId id) {
    for (const auto& attempt : queue_.running_attempts()) {
      if (attempt.id == id) return attempt.slurm_job_id;
    }
    return std::nullopt;
  }
  std::filesystem::path batch_folder(JobId id, int attempt) const {
    return folder_.path() / "data" / "slurm" / (std::to_string(id) + "-" + std::to_string(attempt));
  }
  // What liqdem run leaves in the batch folder when it succeeds.
  void finish_run(JobId id, int attempt) {
    const auto folder = batch_folder(id, attempt);
    std::filesystem::create_directories(folder);
    std::ofstream(folder / (std::to_string(id) + ".h5")) << "result";
    std::ofstream(folder / "summary.json")
        << R"({"result_file":"x.h5","wall_seconds":1.5,"steps":10,"particle_steps_per_second":7.0,"liquefied":true})";
    std::ofstream(folder / "exit_status") << "0\n";
  }
  TemporaryFolder folder_;
  FakeSlurm fake_;
  JobQueue queue_;
  ResultFolder results_;
};

TEST_F(SlurmExecutorStates, CompletedSucceedsNodeFailureResubmitsCancelScancels) {
  const auto done = queue_.submit(kSlurmCase, std::nullopt);
  const auto cut_off = queue_.submit(kSlurmCase, std::nullopt);
  auto slurm = executor();
  ASSERT_TRUE(wait_until([&] { return slurm_id(done) && slurm_id(cut_off); }));
  const auto done_in_slurm = *slurm_id(done);
  fake_.set_state(done_in_slurm, "RUNNING");
  finish_run(done, 1);
  fake_.set_state(done_in_slurm, "COMPLETED");
  ASSERT_TRUE(wait_until([&] { return queue_.find(done)->state == JobState::succeeded; }));
  EXPECT_EQ(queue_.find(done)->summary.at("steps"), 10);
  EXPECT_TRUE(results_.existing_result(done));

  // A node failure cuts the attempt off: a second attempt, a second batch job.
  fake_.set_state(*slurm_id(cut_off), "NODE_FAIL");
  ASSERT_TRUE(wait_until([&] { return queue_.find(cut_off)->attempts == 2 && slurm_id(cut_off); }));
  EXPECT_EQ(queue_.attempt_outcomes(cut_off), (std::vector<std::string>{"crashed", "running"}));
  EXPECT_EQ(fake_.submissions(), 3);

  // Cancel: scancel, and cancelled once Slurm says CANCELLED.
  const auto second = *slurm_id(cut_off);
  EXPECT_EQ(queue_.request_cancel(cut_off), CancelOutcome::cancelling);
  slurm->interrupt(cut_off);
  ASSERT_TRUE(wait_until([&] { return queue_.find(cut_off)->state == JobState::cancelled; }));
  EXPECT_EQ(parse_job_lines(fake_.jobs()).at(second).state, "CANCELLED");
  EXPECT_EQ(fake_.submissions(), 3);
}

TEST_F(SlurmExecutorStates, ABatchJobSubmittedButNotRecordedIsFoundByNameNotSubmittedAgain) {
  const auto first = queue_.submit(kSlurmCase, std::nullopt);
  {
    auto slurm = executor();
    ASSERT_TRUE(wait_until([&] { return slurm_id(first).has_value(); }));
  }
  const auto name = parse_job_lines(fake_.jobs()).at(*slurm_id(first)).name;
  const auto prefix = name.substr(0, name.size() - (std::to_string(first) + "-1").size());
  // A daemon that died between sbatch and recording the id: claimed, submitted, no id recorded.
  const auto orphan = queue_.submit(kSlurmCase, std::nullopt);
  ASSERT_EQ(queue_.claim_next()->id, orphan);
  fake_.add(77, prefix + std::to_string(orphan) + "-1", "RUNNING");
  const auto before = fake_.submissions();
  auto slurm = executor();
  ASSERT_TRUE(wait_until([&] { return slurm_id(orphan) == 77; }));
  EXPECT_EQ(fake_.submissions(), before) << "submitted again instead of re-attached";
  finish_run(orphan, 1);
  fake_.set_state(77, "COMPLETED");
  ASSERT_TRUE(wait_until([&] { return queue_.find(orphan)->state == JobState::succeeded; }));
  EXPECT_EQ(queue_.attempt_outcomes(orphan), (std::vector<std::string>{"succeeded"}));
}

TEST_F(SlurmExecutorStates, ARunningBatchJobsProgressFileReachesTheQueue) {
  const auto id = queue_.submit(kSlurmCase, std::nullopt);
  auto slurm = executor();
  ASSERT_TRUE(wait_until([&] { return slurm_id(id).has_value(); }));
  EXPECT_NE(read_text(batch_folder(id, 1) / "run.sh").find("--progress-file progress.json"), std::string::npos)
      << "the batch script's run keeps no progress file";
  fake_.set_state(*slurm_id(id), "RUNNING");
  // As liqdem run --progress-file writes it on the node.
  RunProgress progress;
  progress.fraction = 0.25;
  progress.simulated_time = 0.4;
  progress.stage = "shear";
  progress.particle_steps_per_second = 2.5e5;
  progress.eta_seconds = 600;
  write_progress_file(batch_folder(id, 1) / "progress.json", progress);
  ASSERT_TRUE(wait_until([&] { return queue_.find(id)->progress == 0.25; }));
  auto job = *queue_.find(id);
  EXPECT_EQ(job.state, JobState::running);
  EXPECT_EQ(job.stage, "shear");
  EXPECT_EQ(job.eta_seconds, 600);
  EXPECT_EQ(job.particle_steps_per_second, 2.5e5);
  progress.fraction = 0.5;
  progress.eta_seconds = 400;
  write_progress_file(batch_folder(id, 1) / "progress.json", progress);
  ASSERT_TRUE(wait_until([&] { return queue_.find(id)->progress == 0.5; }));
  EXPECT_EQ(queue_.find(id)->eta_seconds, 400);
}

TEST_F(SlurmExecutorStates, FailingSbatchIsTriedAgainWithDoublingPausesThenTheJobFailsWithItsReason) {
  fake_.fail_sbatch(1000);
  const auto id = queue_.submit(kSlurmCase, std::nullopt);
  auto slurm = executor(4);
  ASSERT_TRUE(wait_until([&] { return queue_.find(id)->state == JobState::failed; }));
  const auto error = queue_.find(id)->error;
  EXPECT_NE(error.find("sbatch failed 4 times"), std::string::npos) << error;
  EXPECT_NE(error.find("Unable to contact slurm controller"), std::string::npos) << error;
  std::this_thread::sleep_for(10 * kPoll);
  const auto calls = fake_.sbatch_calls();
  ASSERT_EQ(calls.size(), 4u) << "tried again after the job failed, or fewer times than --slurm-submit-tries";
  // The pauses after the 1st, 2nd and 3rd failure: one poll interval, two, four (at least; a
  // loaded machine only makes them longer).
  for (std::size_t i = 1; i < calls.size(); ++i) {
    const double pause = std::chrono::duration<double>(kPoll).count() * static_cast<double>(1 << (i - 1));
    EXPECT_GE(calls[i] - calls[i - 1], pause) << "between sbatch " << i << " and " << i + 1;
  }
  EXPECT_EQ(fake_.submissions(), 0);
}

TEST_F(SlurmExecutorStates, SbatchFailingTwiceThenTakingTheJobSubmitsItOnce) {
  fake_.fail_sbatch(2);
  const auto id = queue_.submit(kSlurmCase, std::nullopt);
  auto slurm = executor(4);
  ASSERT_TRUE(wait_until([&] { return slurm_id(id).has_value(); }));
  EXPECT_EQ(fake_.sbatch_calls().size(), 3u);
  EXPECT_EQ(fake_.submissions(), 1);
  finish_run(id, 1);
  fake_.set_state(*slurm_id(id), "COMPLETED");
  ASSERT_TRUE(wait_until([&] { return queue_.find(id)->state == JobState::succeeded; }));
  EXPECT_EQ(fake_.sbatch_calls().size(), 3u);
}

TEST_F(SlurmExecutorStates, AnSbatchThatFailedAfterSlurmTookTheJobIsFoundByNameNotSubmittedAgain) {
  fake_.take_the_next_job_but_fail_sbatch();
  const auto id = queue_.submit(kSlurmCase, std::nullopt);
  auto slurm = executor();
  ASSERT_TRUE(wait_until([&] { return slurm_id(id).has_value(); }));
  EXPECT_EQ(slurm_id(id), 1);
  std::this_thread::sleep_for(10 * kPoll);
  EXPECT_EQ(fake_.sbatch_calls().size(), 1u) << "submitted again although Slurm had the job";
  EXPECT_EQ(fake_.submissions(), 1);
}

}  // namespace
}  // namespace liqdem::service
