#pragma once
// The `liqdem` command line: talks to liqdemd (submit, list, status, wait, fetch, cancel) and
// runs cases locally with the core (run, validate, plot). The executable supplies the core's
// functions; tests supply stand-ins and capture the output.
#include <atomic>
#include <filesystem>
#include <functional>
#include <ostream>
#include <vector>

#include "server/CaseRunner.hpp"

namespace liqdem::cli {

// Writes the plots of a result file into output_dir; returns the files written.
using PlotFunction = std::function<std::vector<std::filesystem::path>(
    const std::filesystem::path& result_file, const std::filesystem::path& output_dir)>;

struct LocalCommands {
  service::CaseRunner* runner = nullptr;  // for run and validate
  PlotFunction plot;                      // empty: this build cannot plot
};

struct CliStreams {
  std::ostream& out;  // results (human text or --json)
  std::ostream& err;  // messages and progress
  bool err_is_terminal = false;
  const std::atomic<bool>* interrupted = nullptr;  // set on Ctrl-C: cancels a run, ends a wait
};

// Exit codes of liqdem.
enum ExitCode : int {
  kExitOk = 0,
  kExitJobFailed = 1,     // the job or local run failed or was cancelled
  kExitUsage = 2,         // bad arguments, invalid case, unknown job, request refused
  kExitUnreachable = 3,   // no answer from the daemon, or it failed internally (5xx)
  kExitInterrupted = 130  // Ctrl-C
};

int liqdem_main(int argc, const char* const* argv, const LocalCommands& local,
                const CliStreams& streams);

}  // namespace liqdem::cli
