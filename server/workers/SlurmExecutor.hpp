#pragma once
// The Slurm executor: each job the queue hands out becomes a Slurm batch job that runs
// `liqdem run` on a compute node, in <data>/slurm/<id>-<attempt>/ of the data folder the nodes
// share. One thread polls Slurm (squeue, sacct where accounting is on) and brings the states into
// the queue; cancel is scancel. The batch jobs outlive the daemon: their ids are in the job
// database (attempts.slurm_job_id), and a restarted daemon re-attaches to them. A batch job is
// named liqdem-<tag>-<job>-<attempt> (tag: from the data folder), so an attempt whose id was not
// yet recorded when the daemon died is found by name instead of being submitted again.
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "server/ResultFolder.hpp"
#include "server/queue/JobQueue.hpp"
#include "server/workers/JobExecutor.hpp"
#include "server/workers/SlurmCommands.hpp"

namespace liqdem::service {

class SlurmExecutor final : public JobExecutor {
 public:
  // max_jobs: how many jobs are in Slurm at once. max_attempts: attempts cut off by node
  // failures (or lost by Slurm) after which a job is failed.
  SlurmExecutor(JobQueue& queue, const ResultFolder& results, std::filesystem::path data_dir,
                SlurmSettings settings, int max_jobs);
  ~SlurmExecutor() override;
  SlurmExecutor(const SlurmExecutor&) = delete;
  SlurmExecutor& operator=(const SlurmExecutor&) = delete;

  // Checks the settings with sbatch --test-only (throws naming Slurm's refusal) and counts the
  // jobs it re-attaches to; they are looked after from the first poll on.
  std::string recover(int max_attempts) override;
  void start() override;
  void wake() override;
  void interrupt(JobId id) override;  // the next poll scancels it
  // Stops polling. The batch jobs keep running in Slurm; the next liqdemd re-attaches to them.
  void stop() override;
  int capacity() const override { return max_jobs_; }
  std::string name() const override { return "slurm"; }

 private:
  using WallClock = std::chrono::system_clock;
  using SteadyClock = std::chrono::steady_clock;
  struct SubmitRetry {
    int failures;
    SteadyClock::time_point first_failure;
    SteadyClock::time_point next_try;
  };
  void poll_loop();
  void poll();
  // Handles one running job against Slurm's listing; returns false if it is still in Slurm.
  bool follow(const RunningAttempt& attempt, const std::map<SlurmJobId, SlurmJobState>& listing,
              const std::map<std::string, SlurmJobId>& by_name);
  void submit(JobId id, int attempt, std::optional<JobId> depends_on);
  void settle(const RunningAttempt& attempt, SlurmPhase phase, const std::string& slurm_state);
  // After a failed sbatch: when to try again, or the job fails once submit_tries are used up.
  void backed_off(JobId id, const std::string& error);
  // The run's progress file (liqdem run --progress-file) into the queue, when it changed.
  void report_progress(JobId id, const std::filesystem::path& folder);
  std::filesystem::path folder_of(JobId id, int attempt) const;
  std::string job_name(JobId id, int attempt) const;
  // What the batch job left in its folder about how its run ended (exit_status), if it ended.
  std::optional<int> exit_status_file(const std::filesystem::path& folder) const;
  std::string timing_text(JobId id, const std::filesystem::path& folder) const;

  JobQueue& queue_;
  const ResultFolder& results_;
  std::filesystem::path slurm_dir_;  // <data>/slurm, canonical
  SlurmCommands slurm_;
  int max_jobs_;
  int max_attempts_ = 3;
  std::string name_prefix_;

  std::mutex mutex_;
  std::condition_variable wakeup_;
  bool woken_ = false;
  bool stopping_ = false;
  std::thread poller_;
  // Only the poller's thread uses these.
  std::set<SlurmJobId> cancels_sent_;
  std::map<JobId, int> missing_polls_;        // polls in a row that Slurm did not know the job
  std::map<JobId, WallClock::time_point> submitted_at_;
  std::map<JobId, SubmitRetry> submit_retries_;  // jobs whose sbatch failed, not yet submitted
  std::map<JobId, std::filesystem::file_time_type> progress_seen_;  // progress file last reported
  WallClock::time_point last_error_logged_{};
};

}  // namespace liqdem::service
