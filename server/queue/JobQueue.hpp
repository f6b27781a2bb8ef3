#pragma once
// The job queue: one SQLite database in WAL mode. Every state change is a BEGIN IMMEDIATE
// transaction on the one writer connection, so a claim is atomic even between processes sharing
// the file. Reads go through separate read-only connections, which WAL lets proceed while a
// writer (ours or another process's) holds the write lock.
#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/stages/RunOptions.hpp"
#include "server/queue/Job.hpp"
#include "server/queue/SqliteDatabase.hpp"

namespace liqdem::service {

enum class CancelOutcome { not_found, cancelled, cancelling, already_finished };

// What start-up did with the jobs a stopped daemon left running.
struct RecoveryReport {
  int requeued = 0;
  int cancelled = 0;  // a cancel had been asked for before the daemon stopped
  int failed = 0;     // cut off by crashes max_crashes times already
};

// A running job's current attempt, as an executor whose runs outlive the daemon (Slurm) needs it.
struct RunningAttempt {
  JobId id = 0;
  int number = 0;                           // the attempt's number (jobs.attempts)
  std::optional<std::int64_t> slurm_job_id; // set once its batch job was submitted
  std::optional<JobId> depends_on;
  bool cancel_requested = false;
};

struct QueueSettings {
  // How long a write waits for a lock another connection holds before it fails as busy.
  std::chrono::milliseconds busy_timeout{5000};
};

// What a submission with an Idempotency-Key did.
struct SubmitOutcome {
  JobId id = 0;
  bool created = false;     // false: the key named an earlier submission of the same case
};

// The key was used before for a different case.
struct IdempotencyKeyReused : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class JobQueue {
 public:
  // Throws std::runtime_error naming the file when the database is damaged (PRAGMA
  // quick_check) or cannot be opened, so a daemon refuses to start on it.
  explicit JobQueue(const std::filesystem::path& db_file, QueueSettings settings = {});

  JobId submit(const nlohmann::json& case_json, std::optional<JobId> depends_on);
  // With a key: a second submission under the same key returns the first one's job instead of
  // queueing another; throws IdempotencyKeyReused if the case differs.
  SubmitOutcome submit(const nlohmann::json& case_json, std::optional<JobId> depends_on,
                       const std::string& idempotency_key);
  std::optional<JobRecord> find(JobId id);
  std::optional<nlohmann::json> case_of(JobId id);  // the case as submitted
  // Newest first.
  std::vector<JobRecord> list(std::optional<JobState> state, int limit, int offset);
  std::int64_t count(std::optional<JobState> state);
  std::map<JobState, std::int64_t> count_by_state();

  // Marks the oldest queued job whose dependency (if any) succeeded as running and returns it.
  std::optional<ClaimedJob> claim_next();
  // Returns whether a cancel was asked for, so a worker also learns it through the database.
  bool report_progress(JobId id, const RunProgress& progress);
  bool cancel_requested(JobId id);
  // last: where the run ended (its final progress report), recorded with the outcome.
  void finish_succeeded(JobId id, const RunSummary& summary, const RunProgress& last);
  void finish_failed(JobId id, const std::string& error);
  void finish_cancelled(JobId id);
  // Puts a running job back in the queue (graceful shutdown); its attempt is recorded as ended
  // by a shutdown, which does not count against max_crashes.
  void requeue(JobId id);
  CancelOutcome request_cancel(JobId id);

  // For start-up: jobs left running by a daemon that stopped without finishing them. Their
  // attempts are recorded as crashed; a job whose attempts crashed max_crashes times is failed.
  RecoveryReport recover_interrupted(int max_crashes);
  // The running jobs, oldest first, each with its current attempt.
  std::vector<RunningAttempt> running_attempts();
  void record_slurm_job(JobId id, int attempt, std::int64_t slurm_job_id);
  // Running jobs whose current attempt is a Slurm job: an in-process daemon must not take them.
  std::int64_t count_running_in_slurm();
  // The current attempt was cut off by something other than the job (a node failure): it is
  // recorded as crashed and the job queued again, or failed with why once max_crashes attempts
  // crashed. Returns whether it was queued again.
  bool end_crashed_attempt(JobId id, int max_crashes, const std::string& why);
  // How each attempt of a job ended: "running", "succeeded", "failed", "cancelled", "shutdown"
  // or "crashed", oldest first.
  std::vector<std::string> attempt_outcomes(JobId id);

 private:
  template <class Body>
  auto write(Body&& body);
  template <class Body>
  auto read(Body&& body);
  void check_integrity(const std::filesystem::path& db_file);
  void create_schema();
  // Fails, transitively, every queued job whose dependency failed or was cancelled.
  void fail_jobs_with_dead_dependency();
  void end_attempt(JobId id, const char* outcome);
  void finish(JobId id, JobState state, const std::string& error);

  std::filesystem::path file_;
  QueueSettings settings_;
  std::mutex write_mutex_;
  SqliteDatabase db_;  // the writer
  std::mutex readers_mutex_;
  std::vector<std::unique_ptr<SqliteDatabase>> idle_readers_;
};

}  // namespace liqdem::service
