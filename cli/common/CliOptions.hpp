#pragma once
// What every `liqdem` command shares: the parsed options, the streams, the exit codes and the
// reading of a case file.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace liqdem::cli {

using JobId = std::int64_t;

struct CliStreams {
  std::ostream& out;  // results (human text or --json)
  std::ostream& err;  // messages and progress
  bool err_is_terminal = false;
  const std::atomic<bool>* interrupted = nullptr;  // set on Ctrl-C: cancels a run, ends a wait

  bool was_interrupted() const { return interrupted && *interrupted; }
  // Sleeps for seconds in short slices, so Ctrl-C is noticed; false if it came meanwhile.
  bool pause(double seconds) const;
};

// Exit codes of liqdem.
enum ExitCode : int {
  kExitOk = 0,
  kExitJobFailed = 1,     // the job or local run failed or was cancelled
  kExitUsage = 2,         // bad arguments, invalid case, unknown job, request refused
  kExitUnreachable = 3,   // no answer from the daemon, or it failed internally (5xx)
  kExitInterrupted = 130  // Ctrl-C
};

// A mistake of the user's: exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline constexpr const char* kDefaultServer = "http://127.0.0.1:7431";

struct CliOptions {
  std::string server = kDefaultServer;
  std::string token;
  bool json = false;
  std::filesystem::path case_file;
  std::filesystem::path output;
  std::filesystem::path result_file;
  bool wait = false;
  double interval = 0.5;
  double retry_for = 60.0;  // s of trying again while the daemon does not answer
  JobId id = 0;
  std::optional<std::string> state;
  std::string figure_format = "png";
  int limit = 50;
  int offset = 0;
  int threads = 0;
  std::filesystem::path progress_file;  // run: where the latest progress is kept for another process
  bool quick = false;
  bool no_stability = false;
  std::vector<std::string> cases;
  std::filesystem::path report = "docs/verification.md";
  std::string report_format = "svg";
};

// The case file as JSON; throws UsageError when it cannot be read or is not JSON.
nlohmann::json read_case(const std::filesystem::path& file);
// The same for any JSON file; what names it in the message ("sweep file", "sweep table").
nlohmann::json read_json_file(const std::filesystem::path& file, const std::string& what);

// errors: [{"path", "message"}], as the daemon's 400 and case_errors_json give them.
void print_case_errors(std::ostream& err, const std::string& what, const nlohmann::json& errors);

}  // namespace liqdem::cli
