#include "server/workers/WorkerPool.hpp"

#include <chrono>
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
}  // namespace

WorkerPool::WorkerPool(JobQueue& queue, CaseRunner& runner, const ResultFolder& results,
                       WorkerSettings settings)
    : queue_(queue), runner_(runner), results_(results), settings_(settings) {
  if (settings_.workers < 1) {
    throw std::invalid_argument("workers must be at least 1, got " +
                                std::to_string(settings_.workers));
  }
}

WorkerPool::~WorkerPool() { stop_and_requeue(); }

void WorkerPool::start() {
  std::lock_guard lock(mutex_);
  for (int i = 0; i < settings_.workers; ++i) threads_.emplace_back([this] { work(); });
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
  if (auto found = running_.find(id); found != running_.end()) *found->second = true;
}

void WorkerPool::stop_and_requeue() {
  std::vector<std::thread> threads;
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    for (auto& [id, cancel] : running_) *cancel = true;
    threads.swap(threads_);
  }
  wakeup_.notify_all();
  for (auto& thread : threads) thread.join();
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

RunOptions WorkerPool::options_for(const ClaimedJob& job, std::atomic<bool>& cancel,
                                   RunProgress& latest) {
  RunOptions options;
  options.result_file = results_.running_file(job.id);
  options.cancel = &cancel;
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
  options.on_progress = [this, id = job.id, &cancel, &latest,
                         last_report = Clock::time_point()](const RunProgress& progress) mutable {
    latest = progress;
    const auto now = Clock::now();
    if (now - last_report < kProgressInterval) return;
    last_report = now;
    try {
      if (queue_.report_progress(id, progress)) cancel = true;
    } catch (const std::exception& error) {
      log_event("job " + std::to_string(id) + ": progress not recorded: " + error.what());
    }
  };
  return options;
}

void WorkerPool::run_claimed(const ClaimedJob& job) {
  std::atomic<bool> cancel{false};
  // Unregisters the flag however this function ends, so interrupt() never sees a dead flag.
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
    running_[job.id] = &cancel;
    if (stopping_) cancel = true;
  }
  const Registration registration{*this, job.id};
  // A cancel recorded between the claim and the registration above would be missed by
  // interrupt(); reading the queue after registering closes that gap.
  if (queue_.cancel_requested(job.id)) cancel = true;
  log_event("job " + std::to_string(job.id) + ": running (attempt " +
            std::to_string(job.attempts) + ")");
  try {
    if (cancel) throw RunCancelled();
    RunProgress latest;
    const auto summary = runner_.run(job.case_json, options_for(job, cancel, latest));
    // The last progress report may have fallen between two writes; record where the run ended.
    queue_.report_progress(job.id, latest);
    results_.publish(job.id);
    queue_.finish_succeeded(job.id, summary);
    log_event("job " + std::to_string(job.id) + ": succeeded");
  } catch (const RunCancelled&) {
    results_.discard_running(job.id);
    if (queue_.cancel_requested(job.id)) {
      queue_.finish_cancelled(job.id);
      log_event("job " + std::to_string(job.id) + ": cancelled");
    } else {
      queue_.requeue(job.id);
      log_event("job " + std::to_string(job.id) + ": interrupted by shutdown, queued again");
    }
  } catch (const std::exception& error) {
    results_.discard_running(job.id);
    queue_.finish_failed(job.id, error.what());
    log_event("job " + std::to_string(job.id) + ": failed: " + error.what());
  }
}

}  // namespace liqdem::service
