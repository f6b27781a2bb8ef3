#pragma once
// Runs a program with an argument vector (fork/exec, no shell) and a time limit, and collects
// its exit status and output. Every failure to run it is a value with context, not an exception.
#include <chrono>
#include <string>
#include <vector>

namespace liqdem::service {

struct ProcessOutcome {
  std::vector<std::string> argv;
  int exit_status = -1;  // the program's exit status; -1 when it did not exit normally
  bool timed_out = false;
  std::string out;       // stdout
  std::string err;       // stderr
  std::string failure;   // why it could not be started or waited for; empty otherwise
  bool ok() const { return failure.empty() && !timed_out && exit_status == 0; }
  // "sbatch --parsable ...: exited with 1: <stderr>", for errors and the event log.
  std::string describe() const;
};

// Kills the program (SIGKILL) once timeout has passed; its output is capped at 1 MiB per stream.
ProcessOutcome run_process(const std::vector<std::string>& argv, std::chrono::milliseconds timeout);

}  // namespace liqdem::service
