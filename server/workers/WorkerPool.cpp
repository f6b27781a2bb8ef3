#include "server/workers/WorkerPool.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "server/EventLog.hpp"

namespace liqdem::service {

namespace {
using Clock = std::chrono::steady_clock;
// Progress goes to the database at most four times per second: often enough for a smooth
// progress bar, rare enough that hundreds of status polls per second are not slowed down.
constexpr auto kProgressInterval = std::chrono::milliseconds(250);
// An idle worker also looks at the queue this often, in case a wake-up came from elsewhere
// (another process sharing the database).
constexpr auto kIdlePoll = std::chrono::seconds(1);
// After a database error a worker pauses before claiming again instead of spinning.
constexpr auto kErrorPause = std::chrono::milliseconds(500);
// Retries of a refused outcome start this far apart and double up to the cap.
constexpr auto kFirstRetryPause = std::chrono::milliseconds(50);
constexpr auto kMaxRetryPause = std::chrono::milliseconds(1000);

// What a client may read of a database error: SQLite's message, not the statement.
std::string refusal_text(const std::exception& error) {
  if (const auto* sqlite = dynamic_cast<const SqliteError*>(&error)) return sqlite->sqlite_message();
  return error.what();
}
}  // namespace

WorkerPool::WorkerPool(JobQueue& queue, CaseRunner& runner, const ResultFolder& results,
                       WorkerSettings settings)
    : queue_(queue), runner_(runner), results_(results), settings_(settings) {
  if (settings_.workers < 1) {
    throw std::invalid_argument("workers must be at least 1, got " +
                                std::to_string(settings_.workers));
  }
}

WorkerPool::~WorkerPool() { stop(); }

std::string WorkerPool::recover(int max_attempts) {
  if (const auto in_slurm = queue_.count_running_in_slurm(); in_slurm > 0) {
    throw std::runtime_error("the job database has " + std::to_string(in_slurm) +
                             " jobs running as Slurm batch jobs; start liqdemd with --executor "
                             "slurm until they have ended, so they are neither lost nor run twice");
  }
  const auto recovered = queue_.recover_interrupted(max_attempts);
  results_.clear_running();  // no run is going yet; whatever is there was cut off
  if (recovered.requeued + recovered.cancelled + recovered.failed == 0) return "";
  return "recovered jobs left running: " + std::to_string(recovered.requeued) +
         " queued again, " + std::to_string(recovered.cancelled) + " cancelled, " +
         std::to_string(recovered.failed) + " failed after too many attempts";
}

void WorkerPool::start() {
  std::lock_guard lock(mutex_);
  for (int i = 0; i < settings_.workers; ++i) threads_.emplace_back([this] { work(); });
  progress_writer_ = std::thread([this] { write_progress(); });
}

void WorkerPool::wake() {
  {
    std::lock_guard lock(mutex_);
    ++wake_count_;
  }
  wakeup_.notify_all();
}

void WorkerPool::interrupt(JobId id) {
  std::lock_guard lock(mutex_);
  if (auto found = running_.find(id); found != running_.end()) found->second->cancel = true;
}

void WorkerPool::stop() {
  std::vector<std::thread> threads;
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    for (auto& [id, slot] : running_) slot->cancel = true;
    threads.swap(threads_);
  }
  wakeup_.notify_all();
  for (auto& thread : threads) thread.join();
  if (progress_writer_.joinable()) progress_writer_.join();
}

void WorkerPool::work() {
  std::uint64_t seen = 0;
  while (true) {
    {
      std::lock_guard lock(mutex_);
      if (stopping_) return;
      seen = wake_count_;
    }
    try {
      if (auto job = queue_.claim_next()) {
        run_claimed(*job);
        wake();  // jobs waiting for this one may be ready now
        continue;
      }
    } catch (const std::exception& error) {
      log_event(std::string("worker: job queue error: ") + error.what());
      std::unique_lock lock(mutex_);
      wakeup_.wait_for(lock, kErrorPause, [&] { return stopping_; });
      continue;
    }
    std::unique_lock lock(mutex_);
    wakeup_.wait_for(lock, kIdlePoll, [&] { return stopping_ || wake_count_ != seen; });
  }
}

void WorkerPool::write_progress() {
  while (true) {
    std::vector<std::pair<JobId, RunProgress>> reports;
    {
      std::unique_lock lock(mutex_);
      if (wakeup_.wait_for(lock, kProgressInterval, [&] { return stopping_; })) return;
      for (auto& [id, slot] : running_) {
        std::lock_guard slot_lock(slot->mutex);
        if (slot->unwritten) reports.emplace_back(id, *std::exchange(slot->unwritten, std::nullopt));
      }
    }
    for (const auto& [id, progress] : reports) {
      try {
        if (!queue_.report_progress(id, progress)) continue;
        interrupt(id);  // a cancel was recorded, perhaps by another process sharing the database
      } catch (const std::exception& error) {
        log_event("job " + std::to_string(id) + ": progress not recorded: " + error.what());
      }
    }
  }
}

RunOptions WorkerPool::options_for(const ClaimedJob& job, RunSlot& slot, RunProgress& latest) {
  RunOptions options;
  options.result_file = results_.running_file(job.id);
  options.cancel = &slot.cancel;
  options.threads = settings_.threads_per_job;
  if (job.depends_on) {
    const auto from = results_.existing_result(*job.depends_on);
    if (!from) {
      throw std::runtime_error("starts from job " + std::to_string(*job.depends_on) +
                               ", which succeeded but whose result file is missing from the "
                               "data folder");
    }
    options.start_from = *from;
  }
  // Called on the run's thread: it only hands the report over, the progress writer records it.
  options.on_progress = [&slot, &latest](const RunProgress& progress) {
    latest = progress;
    std::lock_guard lock(slot.mutex);
    slot.unwritten = progress;
  };
  return options;
}

std::optional<std::string> WorkerPool::record(JobId id, const char* what,
                                              const std::function<void()>& write) {
  const auto give_up = Clock::now() + settings_.record_retry_for;
  auto pause = std::chrono::milliseconds(kFirstRetryPause);
  while (true) {
    try {
      write();
      return std::nullopt;
    } catch (const std::exception& error) {
      log_event("job " + std::to_string(id) + ": recording its " + what + " failed: " + error.what());
      if (Clock::now() + pause > give_up) return refusal_text(error);
    }
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::milliseconds(kMaxRetryPause));
  }
}

void WorkerPool::run_claimed(const ClaimedJob& job) {
  RunSlot slot;
  // Unregisters the slot however this function ends, so no other thread sees a dead slot.
  struct Registration {
    WorkerPool& pool;
    JobId id;
    ~Registration() {
      std::lock_guard lock(pool.mutex_);
      pool.running_.erase(id);
    }
  };
  {
    std::lock_guard lock(mutex_);
    running_[job.id] = &slot;
    if (stopping_) slot.cancel = true;
  }
  const Registration registration{*this, job.id};
  const auto id_text = std::to_string(job.id);
  log_event("job " + id_text + ": running (attempt " + std::to_string(job.attempts) + ")");

  enum class Ending { succeeded, cancelled, shut_down, failed };
  Ending ending = Ending::failed;
  std::string error;
  RunSummary summary;
  RunProgress latest;
  try {
    // A cancel recorded between the claim and the registration above would be missed by
    // interrupt(); reading the queue after registering closes that gap.
    if (slot.cancel || queue_.cancel_requested(job.id)) throw RunCancelled();
    summary = runner_.run(job.case_json, options_for(job, slot, latest));
    results_.publish(job.id);
    ending = Ending::succeeded;
  } catch (const RunCancelled&) {
    bool cancel_asked = false;
    try {
      cancel_asked = queue_.cancel_requested(job.id);
    } catch (const std::exception& read_error) {
      log_event("job " + id_text + ": cannot read its cancel request: " + read_error.what());
    }
    ending = cancel_asked ? Ending::cancelled : Ending::shut_down;
  } catch (const std::exception& run_error) {
    error = run_error.what();
  }
  if (ending != Ending::succeeded) results_.discard_running(job.id);

  if (ending == Ending::succeeded) {
    const auto refused =
        record(job.id, "success", [&] { queue_.finish_succeeded(job.id, summary, latest); });
    if (!refused) {
      log_event("job " + id_text + ": succeeded");
      return;
    }
    ending = Ending::failed;
    error = "the run succeeded, but the job database refused to record it (" + *refused +
            "); its result file is kept in the data folder as results/" + id_text + ".h5";
  }
  std::optional<std::string> refused;
  if (ending == Ending::cancelled) {
    refused = record(job.id, "cancellation", [&] { queue_.finish_cancelled(job.id); });
    if (!refused) log_event("job " + id_text + ": cancelled");
  } else if (ending == Ending::shut_down) {
    refused = record(job.id, "return to the queue", [&] { queue_.requeue(job.id); });
    if (!refused) log_event("job " + id_text + ": interrupted by shutdown, queued again");
  } else {
    refused = record(job.id, "failure", [&] { queue_.finish_failed(job.id, error); });
    if (!refused) log_event("job " + id_text + ": failed: " + error);
  }
  if (refused) {
    log_event("job " + id_text + ": left running in the database, which refused every write (" +
              *refused + "); the next start of liqdemd runs it again");
  }
}

}  // namespace liqdem::service
