#pragma once
// The `liqdem` command line: talks to liqdemd (submit, list, status, wait, fetch, cancel) and
// works locally with the core (run, validate, plot, verify). The executable passes the core's
// CaseRunner; tests pass a scripted stand-in and capture the output.
#include <atomic>
#include <ostream>

#include "server/CaseRunner.hpp"

namespace liqdem::cli {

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

// runner serves run and validate.
int liqdem_main(int argc, const char* const* argv, service::CaseRunner& runner,
                const CliStreams& streams);

}  // namespace liqdem::cli
