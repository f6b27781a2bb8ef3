#pragma once
// The in-process executor: N worker threads that claim jobs from the queue and run them through
// the CaseRunner, and one progress writer that records their progress a few times per second
// and honours cancel requests, so a run's own thread never waits on the database.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "core/run/CaseRunner.hpp"
#include "server/ResultFolder.hpp"
#include "server/queue/JobQueue.hpp"
#include "server/workers/JobExecutor.hpp"

namespace liqdem::service {

struct WorkerSettings {
  int workers = 1;
  int threads_per_job = 1;  // RunOptions::threads of every run
  // How long recording a finished run's outcome is retried when the database refuses it.
  std::chrono::milliseconds record_retry_for{30000};
};

class WorkerPool final : public JobExecutor {
 public:
  WorkerPool(JobQueue& queue, CaseRunner& runner, const ResultFolder& results,
             WorkerSettings settings);
  ~WorkerPool() override;
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // Queues again the jobs a stopped daemon left running (their attempts count as crashed) and
  // clears what their runs left in results/running. Throws if the database has jobs running in
  // Slurm: only the Slurm executor may take those over.
  std::string recover(int max_attempts) override;
  void start() override;
  // Tells idle workers to look at the queue now (a job was submitted or finished).
  void wake() override;
  // Interrupts the run of a job whose cancel is recorded in the queue, if a worker runs it.
  void interrupt(JobId id) override;
  // Stops claiming, interrupts every run and puts those jobs back in the queue; returns once
  // every worker has stopped. Idempotent.
  void stop() override;
  int capacity() const override { return settings_.workers; }
  std::string name() const override { return "workers"; }

 private:
  // What the run's thread and the progress writer share about one running job.
  struct RunSlot {
    std::atomic<bool> cancel{false};
    std::mutex mutex;
    std::optional<RunProgress> unwritten;  // the newest report the writer has not recorded
  };

  void work();
  void write_progress();
  void run_claimed(const ClaimedJob& job);
  RunOptions options_for(const ClaimedJob& job, RunSlot& slot, RunProgress& latest);
  // Runs write until it succeeds, retrying with growing pauses for record_retry_for; returns
  // the last error's message if it never succeeded.
  std::optional<std::string> record(JobId id, const char* what, const std::function<void()>& write);

  JobQueue& queue_;
  CaseRunner& runner_;
  const ResultFolder& results_;
  WorkerSettings settings_;

  std::mutex mutex_;
  std::condition_variable wakeup_;
  std::uint64_t wake_count_ = 0;
  bool stopping_ = false;
  std::map<JobId, RunSlot*> running_;
  std::vector<std::thread> threads_;
  std::thread progress_writer_;
};

}  // namespace liqdem::service
