#include "server/workers/SlurmCommands.hpp"

#include <pwd.h>
#include <unistd.h>

#include <charconv>
#include <set>
#include <sstream>
#include <stdexcept>

#include "server/workers/ChildProcess.hpp"

namespace liqdem::service {

namespace {

std::optional<SlurmJobId> parse_id(std::string_view text) {
  SlurmJobId id = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), id);
  if (error != std::errc() || end != text.data() + text.size() || id <= 0) return std::nullopt;
  return id;
}

std::string user_name() {
  const auto uid = ::getuid();
  passwd entry{};
  passwd* found = nullptr;
  std::string buffer(16384, '\0');
  if (::getpwuid_r(uid, &entry, buffer.data(), buffer.size(), &found) != 0 || found == nullptr) {
    return std::to_string(uid);
  }
  return entry.pw_name;
}

}  // namespace

SlurmPhase slurm_phase(const std::string& state) {
  static const std::set<std::string> failed{"FAILED", "TIMEOUT", "OUT_OF_MEMORY", "DEADLINE"};
  static const std::set<std::string> lost{"NODE_FAIL", "BOOT_FAIL", "PREEMPTED", "REVOKED"};
  if (state == "COMPLETED") return SlurmPhase::completed;
  if (state == "CANCELLED") return SlurmPhase::cancelled;
  if (failed.contains(state)) return SlurmPhase::failed;
  if (lost.contains(state)) return SlurmPhase::lost;
  return SlurmPhase::active;  // PENDING, CONFIGURING, RUNNING, COMPLETING, REQUEUED, SUSPENDED ...
}

std::optional<SlurmJobId> parse_sbatch_reply(const std::string& text) {
  auto line = text.substr(0, text.find('\n'));
  line = line.substr(0, line.find(';'));
  return parse_id(line);
}

std::map<SlurmJobId, SlurmJobState> parse_job_lines(const std::string& text) {
  std::map<SlurmJobId, SlurmJobState> jobs;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    const auto first = line.find('|');
    const auto second = line.rfind('|');
    if (first == std::string::npos || second == first) continue;
    const auto id = parse_id(std::string_view(line).substr(0, first));
    if (!id) continue;
    auto state = line.substr(second + 1);
    state = state.substr(0, state.find(' '));
    jobs[*id] = {*id, line.substr(first + 1, second - first - 1), state};
  }
  return jobs;
}

SlurmCommands::SlurmCommands(SlurmSettings settings)
    : settings_(std::move(settings)), user_(user_name()) {}

std::vector<std::string> SlurmCommands::sbatch_options() const {
  std::vector<std::string> options{"--ntasks=1",
                                   "--cpus-per-task=" + std::to_string(settings_.cpus_per_job)};
  if (!settings_.partition.empty()) options.push_back("--partition=" + settings_.partition);
  if (!settings_.account.empty()) options.push_back("--account=" + settings_.account);
  if (!settings_.time_limit.empty()) options.push_back("--time=" + settings_.time_limit);
  return options;
}

SlurmReply<bool> SlurmCommands::check_settings() const {
  std::vector<std::string> argv{"sbatch", "--test-only"};
  for (auto& option : sbatch_options()) argv.push_back(std::move(option));
  argv.push_back("--wrap=true");
  const auto outcome = run_process(argv, settings_.command_timeout);
  if (!outcome.ok()) return {std::nullopt, outcome.describe()};
  return {true, ""};
}

SlurmReply<SlurmJobId> SlurmCommands::submit(const BatchJob& job) const {
  std::vector<std::string> argv{"sbatch", "--parsable", "--job-name=" + job.name,
                                "--chdir=" + job.folder.string(),
                                "--output=" + (job.folder / "stdout").string(),
                                "--error=" + (job.folder / "stderr").string()};
  for (auto& option : sbatch_options()) argv.push_back(std::move(option));
  argv.push_back(job.script.string());
  const auto outcome = run_process(argv, settings_.command_timeout);
  if (!outcome.ok()) return {std::nullopt, outcome.describe()};
  if (auto id = parse_sbatch_reply(outcome.out)) return {id, ""};
  return {std::nullopt, outcome.describe() + ": no job id in its answer \"" + outcome.out + "\""};
}

SlurmReply<std::map<SlurmJobId, SlurmJobState>> SlurmCommands::list_jobs() const {
  const auto outcome = run_process(
      {"squeue", "--noheader", "--states=all", "--user=" + user_, "--format=%i|%j|%T"},
      settings_.command_timeout);
  if (!outcome.ok()) return {std::nullopt, outcome.describe()};
  return {parse_job_lines(outcome.out), ""};
}

SlurmReply<std::map<SlurmJobId, SlurmJobState>> SlurmCommands::accounting(
    const std::vector<SlurmJobId>& ids) const {
  std::string list;
  for (const auto id : ids) {
    if (!list.empty()) list += ',';
    list += std::to_string(id);
  }
  const auto outcome = run_process({"sacct", "--noheader", "--parsable2", "--allocations",
                                    "--jobs=" + list, "--format=JobIDRaw,JobName,State"},
                                   settings_.command_timeout);
  if (!outcome.ok()) return {std::nullopt, outcome.describe()};
  return {parse_job_lines(outcome.out), ""};
}

SlurmReply<bool> SlurmCommands::cancel(SlurmJobId id) const {
  const auto outcome = run_process({"scancel", std::to_string(id)}, settings_.command_timeout);
  if (!outcome.ok()) return {std::nullopt, outcome.describe()};
  return {true, ""};
}

}  // namespace liqdem::service
