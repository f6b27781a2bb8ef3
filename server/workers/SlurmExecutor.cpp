#include "server/workers/SlurmExecutor.hpp"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/run/RunProgressFile.hpp"
#include "server/EventLog.hpp"

namespace liqdem::service {

namespace fs = std::filesystem;

namespace {

// A job Slurm does not list for this many polls in a row, with no exit status in its folder,
// was lost (its node went away while Slurm forgot it); one missing listing is not enough, as
// a controller fail-over can briefly answer without it.
constexpr int kMissingPollsForLost = 3;
// Repeated Slurm errors (controller down) go to the event log at most this often.
constexpr auto kErrorLogInterval = std::chrono::seconds(30);
// The longest pause between two sbatch tries of one job (the pauses double from the poll interval).
constexpr auto kLongestSubmitPause = std::chrono::minutes(5);

std::string quoted(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string hex_tag(const std::string& text) {
  std::uint32_t hash = 2166136261u;  // FNV-1a
  for (const unsigned char c : text) hash = (hash ^ c) * 16777619u;
  char tag[9];
  std::snprintf(tag, sizeof tag, "%08x", hash);
  return tag;
}

void write_file(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

std::optional<std::string> read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::optional<double> read_seconds(const fs::path& file) {
  const auto text = read_file(file);
  if (!text) return std::nullopt;
  try {
    return std::stod(*text);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// The last lines of a batch job's stderr, for a failure's message.
std::string tail_of(const fs::path& file) {
  constexpr std::size_t kTail = 600;
  auto text = read_file(file).value_or("");
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  if (text.size() > kTail) text = "..." + text.substr(text.size() - kTail);
  return text;
}

// liqdem --json run prints one JSON line: result_file, wall_seconds, steps, ..., liquefied.
RunSummary read_summary(const fs::path& file) {
  const auto text = read_file(file);
  if (!text) throw std::runtime_error("its run printed no summary (" + file.string() + " is missing)");
  try {
    const auto json = nlohmann::json::parse(*text);
    RunSummary summary;
    summary.wall_seconds = json.at("wall_seconds").get<double>();
    summary.steps = json.at("steps").get<long long>();
    summary.particle_steps_per_second = json.at("particle_steps_per_second").get<double>();
    summary.liquefied = json.at("liquefied").get<bool>();
    return summary;
  } catch (const nlohmann::json::exception& error) {
    throw std::runtime_error("its summary " + file.string() + " is not liqdem run's JSON: " +
                             error.what());
  }
}

}  // namespace

SlurmExecutor::SlurmExecutor(JobQueue& queue, const ResultFolder& results, fs::path data_dir,
                             SlurmSettings settings, int max_jobs)
    : queue_(queue), results_(results), slurm_(std::move(settings)), max_jobs_(max_jobs) {
  if (max_jobs_ < 1) {
    throw std::invalid_argument("the Slurm executor needs at least 1 job at once, got " +
                                std::to_string(max_jobs_));
  }
  fs::create_directories(data_dir / "slurm");
  slurm_dir_ = fs::canonical(data_dir / "slurm");
  name_prefix_ = "liqdem-" + hex_tag(slurm_dir_.string()) + "-";
}

SlurmExecutor::~SlurmExecutor() { stop(); }

std::string SlurmExecutor::recover(int max_attempts) {
  max_attempts_ = max_attempts;
  const auto& liqdem = slurm_.settings().liqdem;
  if (::access(liqdem.c_str(), X_OK) != 0) {
    throw std::runtime_error("slurm-liqdem: no executable liqdem at " + liqdem.string() +
                             " (give its path as the compute nodes see it)");
  }
  if (const auto checked = slurm_.check_settings(); !checked.value) {
    throw std::runtime_error("Slurm refuses the executor's settings (partition, account, "
                             "time limit, CPUs): " + checked.error);
  }
  results_.clear_running();  // what an in-process daemon's cut-off runs left; Slurm's write elsewhere
  int attached = 0;
  int unsubmitted = 0;
  for (const auto& attempt : queue_.running_attempts()) ++(attempt.slurm_job_id ? attached : unsubmitted);
  if (attached + unsubmitted == 0) return "";
  return "re-attaching to the jobs left running: " + std::to_string(attached) +
         " in Slurm, " + std::to_string(unsubmitted) +
         " whose batch job is looked up by name and submitted if Slurm has none";
}

void SlurmExecutor::start() {
  std::lock_guard lock(mutex_);
  if (!poller_.joinable() && !stopping_) poller_ = std::thread([this] { poll_loop(); });
}

void SlurmExecutor::wake() {
  {
    std::lock_guard lock(mutex_);
    woken_ = true;
  }
  wakeup_.notify_all();
}

void SlurmExecutor::interrupt(JobId) { wake(); }

void SlurmExecutor::stop() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ && !poller_.joinable()) return;
    stopping_ = true;
  }
  wakeup_.notify_all();
  if (poller_.joinable()) poller_.join();
}

void SlurmExecutor::poll_loop() {
  while (true) {
    poll();
    std::unique_lock lock(mutex_);
    wakeup_.wait_for(lock, slurm_.settings().poll_interval, [&] { return stopping_ || woken_; });
    if (stopping_) return;
    woken_ = false;
  }
}

void SlurmExecutor::poll() {
  const auto log_error = [&](const std::string& message) {
    if (WallClock::now() - last_error_logged_ < kErrorLogInterval) return;
    last_error_logged_ = WallClock::now();
    log_event("slurm: " + message);
  };
  try {
    const auto running = queue_.running_attempts();
    const auto listing = slurm_.list_jobs();
    if (!listing.value) return log_error("cannot list the jobs: " + listing.error);
    std::map<std::string, SlurmJobId> by_name;
    for (const auto& [id, job] : *listing.value) {
      if (job.name.starts_with(name_prefix_)) by_name[job.name] = id;
    }
    int in_slurm = 0;
    for (const auto& attempt : running) {
      try {
        if (!follow(attempt, *listing.value, by_name)) ++in_slurm;
      } catch (const std::exception& error) {
        ++in_slurm;
        log_event("job " + std::to_string(attempt.id) + ": " + error.what() + " (tried again)");
      }
    }
    while (in_slurm < max_jobs_) {
      {
        std::lock_guard lock(mutex_);
        if (stopping_) return;
      }
      const auto job = queue_.claim_next();
      if (!job) break;
      submit(job->id, job->attempts, job->depends_on);
      ++in_slurm;
    }
  } catch (const std::exception& error) {
    log_error(std::string("job queue error: ") + error.what());
  }
}

bool SlurmExecutor::follow(const RunningAttempt& attempt,
                           const std::map<SlurmJobId, SlurmJobState>& listing,
                           const std::map<std::string, SlurmJobId>& by_name) {
  const auto folder = folder_of(attempt.id, attempt.number);
  RunningAttempt current = attempt;
  if (!current.slurm_job_id) {
    if (const auto found = by_name.find(job_name(attempt.id, attempt.number)); found != by_name.end()) {
      queue_.record_slurm_job(attempt.id, attempt.number, found->second);
      submit_retries_.erase(attempt.id);  // an sbatch that seemed to fail had reached Slurm
      current.slurm_job_id = found->second;
      log_event("job " + std::to_string(attempt.id) + ": re-attached to Slurm job " +
                std::to_string(found->second) + " found by its name");
    } else if (const auto status = exit_status_file(folder)) {
      settle(current, *status == 0 ? SlurmPhase::completed : SlurmPhase::failed,
             "ended with exit status " + std::to_string(*status));
      return true;
    } else if (attempt.cancel_requested) {
      submit_retries_.erase(attempt.id);
      queue_.finish_cancelled(attempt.id);
      log_event("job " + std::to_string(attempt.id) + ": cancelled before its batch job was submitted");
      return true;
    } else {
      submit(attempt.id, attempt.number, attempt.depends_on);
      return false;
    }
  }
  const SlurmJobId slurm_id = *current.slurm_job_id;
  std::string state;
  if (const auto entry = listing.find(slurm_id); entry != listing.end()) {
    state = entry->second.state;
  } else if (const auto recorded = slurm_.accounting({slurm_id});
             recorded.value && recorded.value->contains(slurm_id)) {
    state = recorded.value->at(slurm_id).state;
  }
  SlurmPhase phase = SlurmPhase::lost;
  if (!state.empty()) {
    phase = slurm_phase(state);
  } else if (const auto status = exit_status_file(folder)) {
    phase = *status == 0 ? SlurmPhase::completed : SlurmPhase::failed;
    state = "forgotten by Slurm, exit status " + std::to_string(*status);
  } else if (++missing_polls_[attempt.id] < kMissingPollsForLost) {
    return false;
  } else {
    state = "unknown to Slurm (neither squeue nor sacct lists it) and without an exit status";
  }
  missing_polls_.erase(attempt.id);
  if (phase == SlurmPhase::active) {
    if (attempt.cancel_requested && cancels_sent_.insert(slurm_id).second) {
      if (const auto cancelled = slurm_.cancel(slurm_id); !cancelled.value) {
        cancels_sent_.erase(slurm_id);
        log_event("job " + std::to_string(attempt.id) + ": " + cancelled.error + " (tried again)");
      }
    }
    report_progress(attempt.id, folder);
    return false;
  }
  settle(current, phase, state);
  return true;
}

void SlurmExecutor::submit(JobId id, int attempt, std::optional<JobId> depends_on) {
  const auto retry = submit_retries_.find(id);
  if (retry != submit_retries_.end() && SteadyClock::now() < retry->second.next_try) return;
  const auto id_text = std::to_string(id);
  const auto folder = folder_of(id, attempt);
  try {
    auto case_json = queue_.case_of(id).value();
    if (depends_on) {
      // The node reads the specimen from the shared data folder, by its path.
      const auto from = results_.existing_result(*depends_on);
      if (!from) {
        throw std::runtime_error("starts from job " + std::to_string(*depends_on) +
                                 ", which succeeded but whose result file is missing from the "
                                 "data folder");
      }
      case_json["start_from"] = {{"result", from->string()}};
    }
    fs::create_directories(folder);
    write_file(folder / "case.json", case_json.dump(1));
    const auto& settings = slurm_.settings();
    write_file(folder / "run.sh",
               "#!/bin/sh\n"
               "# liqdem job " + id_text + ", attempt " + std::to_string(attempt) +
               ", written by liqdemd's Slurm executor. Slurm may run it again after a requeue.\n"
               "date +%s.%N > started\n"
               "rm -f exit_status ended summary.json progress.json\n" +
               quoted(settings.liqdem.string()) + " --json run case.json -o " + id_text +
               ".h5 --threads " + std::to_string(settings.cpus_per_job) +
               " --progress-file progress.json > summary.json\n"
               "status=$?\n"
               "date +%s.%N > ended\n"
               "echo $status > exit_status\n"
               "exit $status\n");
    fs::permissions(folder / "run.sh", fs::perms::owner_all, fs::perm_options::add);
  } catch (const std::exception& error) {
    submit_retries_.erase(id);
    queue_.finish_failed(id, std::string("cannot prepare its Slurm batch job: ") + error.what());
    log_event("job " + id_text + ": failed: cannot prepare its Slurm batch job: " + error.what());
    return;
  }
  const auto submitted = slurm_.submit({job_name(id, attempt), folder, folder / "run.sh"});
  if (!submitted.value) {
    backed_off(id, submitted.error);
    return;
  }
  submit_retries_.erase(id);
  submitted_at_[id] = WallClock::now();
  queue_.record_slurm_job(id, attempt, *submitted.value);
  log_event("job " + id_text + ": submitted as Slurm job " + std::to_string(*submitted.value) +
            " (attempt " + std::to_string(attempt) + ")");
}

// A failed sbatch leaves the job running with no Slurm id: a later poll looks it up by name (an
// sbatch that timed out may have reached Slurm) and only then tries again, after a pause that
// doubles from the poll interval; after submit_tries failures the job fails with sbatch's reason.
void SlurmExecutor::backed_off(JobId id, const std::string& error) {
  const auto now = SteadyClock::now();
  auto& retry = submit_retries_.try_emplace(id, SubmitRetry{0, now, now}).first->second;
  ++retry.failures;
  const auto tries = slurm_.settings().submit_tries;
  const auto id_text = std::to_string(id);
  if (retry.failures >= tries) {
    char over[40];
    std::snprintf(over, sizeof over, "%.1f", std::chrono::duration<double>(now - retry.first_failure).count());
    const auto why = "sbatch failed " + std::to_string(retry.failures) + " times in " + over +
                     " s (--slurm-submit-tries), so it was not submitted; the last time: " + error;
    submit_retries_.erase(id);
    queue_.finish_failed(id, why);
    log_event("job " + id_text + ": failed: " + why);
    return;
  }
  auto pause = std::chrono::duration_cast<SteadyClock::duration>(slurm_.settings().poll_interval);
  for (int i = 1; i < retry.failures && pause < kLongestSubmitPause; ++i) pause *= 2;
  pause = std::min<SteadyClock::duration>(pause, kLongestSubmitPause);
  retry.next_try = now + pause;
  char text[120];
  std::snprintf(text, sizeof text, "not submitted (sbatch failure %d of %d; tried again in %.3g s): ",
                retry.failures, tries, std::chrono::duration<double>(pause).count());
  log_event("job " + id_text + ": " + text + error);
}

void SlurmExecutor::report_progress(JobId id, const fs::path& folder) {
  std::error_code missing;
  const auto written = fs::last_write_time(folder / "progress.json", missing);
  if (missing) return;
  if (const auto seen = progress_seen_.find(id); seen != progress_seen_.end() && seen->second == written) return;
  const auto progress = read_progress_file(folder / "progress.json");
  if (!progress) return;  // between the run's rewrites; the next poll reads it
  queue_.report_progress(id, *progress);
  progress_seen_[id] = written;
}

void SlurmExecutor::settle(const RunningAttempt& attempt, SlurmPhase phase,
                           const std::string& slurm_state) {
  const auto id = attempt.id;
  const auto id_text = std::to_string(id);
  const auto folder = folder_of(id, attempt.number);
  const auto slurm_text = "Slurm job " + (attempt.slurm_job_id ? std::to_string(*attempt.slurm_job_id)
                                                               : std::string("(id not recorded)"));
  const auto forget = [&] {
    cancels_sent_.erase(attempt.slurm_job_id.value_or(0));
    submitted_at_.erase(id);
    progress_seen_.erase(id);
  };
  if (phase == SlurmPhase::completed) {
    std::string problem;
    RunSummary summary;
    try {
      summary = read_summary(folder / "summary.json");
      // A retry after the database refused the outcome finds the files moved already.
      if (fs::exists(folder / (id_text + ".h5")) || !results_.existing_result(id)) {
        results_.publish_from(id, folder);
      }
    } catch (const std::exception& error) {
      problem = error.what();
    }
    if (problem.empty()) {
      RunProgress last;
      last.fraction = 1.0;
      last.particle_steps_per_second = summary.particle_steps_per_second;
      queue_.finish_succeeded(id, summary, last);
      log_event("job " + id_text + ": succeeded (" + slurm_text + "; " + timing_text(id, folder) + ")");
      forget();
      std::error_code ignored;
      fs::remove_all(folder, ignored);
      return;
    }
    queue_.finish_failed(id, slurm_text + " completed, but " + problem);
    log_event("job " + id_text + ": failed: " + slurm_text + " completed, but " + problem);
    forget();
    return;
  }
  if (attempt.cancel_requested && phase != SlurmPhase::failed) {
    queue_.finish_cancelled(id);
    log_event("job " + id_text + ": cancelled (" + slurm_text + " " + slurm_state + ")");
    forget();
    std::error_code ignored;
    fs::remove_all(folder, ignored);
    return;
  }
  if (phase == SlurmPhase::lost) {
    const auto why = slurm_text + " was cut off: " + slurm_state;
    const bool again = queue_.end_crashed_attempt(id, max_attempts_, why);
    log_event("job " + id_text + ": " + why + (again ? "; queued again" : "; failed"));
    forget();
    return;
  }
  std::string error = phase == SlurmPhase::cancelled
                          ? slurm_text + " was cancelled outside liqdemd (scancel or an administrator)"
                          : slurm_text + " ended " + slurm_state;
  if (const auto tail = tail_of(folder / "stderr"); !tail.empty()) error += ": " + tail;
  error += " (its files: " + folder.string() + ")";
  queue_.finish_failed(id, error);
  log_event("job " + id_text + ": failed: " + error);
  forget();
}

fs::path SlurmExecutor::folder_of(JobId id, int attempt) const {
  return slurm_dir_ / (std::to_string(id) + "-" + std::to_string(attempt));
}

std::string SlurmExecutor::job_name(JobId id, int attempt) const {
  return name_prefix_ + std::to_string(id) + "-" + std::to_string(attempt);
}

std::optional<int> SlurmExecutor::exit_status_file(const fs::path& folder) const {
  const auto text = read_file(folder / "exit_status");
  if (!text) return std::nullopt;
  try {
    return std::stoi(*text);
  } catch (const std::exception&) {
    return std::nullopt;  // being written; the next poll reads it whole
  }
}

// Where the time of a Slurm job went, from its sbatch (this daemon's clock) and the batch
// script's own stamps (the node's clock), for docs/cluster.md's overhead figures.
std::string SlurmExecutor::timing_text(JobId id, const fs::path& folder) const {
  const auto started = read_seconds(folder / "started");
  const auto ended = read_seconds(folder / "ended");
  const auto now = std::chrono::duration<double>(WallClock::now().time_since_epoch()).count();
  char text[200];
  if (!started || !ended) return "no time stamps";
  const auto submitted = submitted_at_.find(id);
  if (submitted == submitted_at_.end()) {
    std::snprintf(text, sizeof text, "ran %.3f s, end to recorded %.3f s", *ended - *started,
                  now - *ended);
  } else {
    const auto sbatch = std::chrono::duration<double>(submitted->second.time_since_epoch()).count();
    std::snprintf(text, sizeof text, "sbatch to start %.3f s, ran %.3f s, end to recorded %.3f s",
                  *started - sbatch, *ended - *started, now - *ended);
  }
  return text;
}

}  // namespace liqdem::service
