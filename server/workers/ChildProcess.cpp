#include "server/workers/ChildProcess.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace liqdem::service {

namespace {

using Clock = std::chrono::steady_clock;
constexpr std::size_t kMaxOutput = 1u << 20;

std::string errno_text(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

// Closes the descriptors it holds however the run ends.
struct Pipe {
  int fd[2] = {-1, -1};
  ~Pipe() {
    for (int& end : fd) {
      if (end >= 0) ::close(end);
    }
  }
  void close_end(int which) {
    ::close(fd[which]);
    fd[which] = -1;
  }
};

std::string trimmed(const std::string& text) {
  const auto end = text.find_last_not_of(" \n\r\t");
  return end == std::string::npos ? "" : text.substr(0, end + 1);
}

}  // namespace

std::string ProcessOutcome::describe() const {
  std::string command;
  for (const auto& arg : argv) {
    if (!command.empty()) command += ' ';
    command += arg;
  }
  if (!failure.empty()) return command + ": " + failure;
  if (timed_out) return command + ": no answer within its time limit (killed)";
  std::string text = command + ": ";
  text += exit_status >= 0 ? "exited with " + std::to_string(exit_status) : "killed by a signal";
  if (const auto message = trimmed(err); !message.empty()) text += ": " + message;
  return text;
}

ProcessOutcome run_process(const std::vector<std::string>& argv, std::chrono::milliseconds timeout) {
  ProcessOutcome outcome;
  outcome.argv = argv;
  if (argv.empty()) {
    outcome.failure = "no program given";
    return outcome;
  }
  // Everything the child needs is built before fork: after it, only async-signal-safe calls.
  std::vector<char*> args;
  for (const auto& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
  args.push_back(nullptr);
  Pipe out, err, exec_error;
  if (::pipe2(out.fd, O_CLOEXEC) != 0 || ::pipe2(err.fd, O_CLOEXEC) != 0 ||
      ::pipe2(exec_error.fd, O_CLOEXEC) != 0) {
    outcome.failure = errno_text("pipe");
    return outcome;
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    outcome.failure = errno_text("fork");
    return outcome;
  }
  if (pid == 0) {
    const int null_in = ::open("/dev/null", O_RDONLY);
    if (null_in >= 0) ::dup2(null_in, 0);
    ::dup2(out.fd[1], 1);
    ::dup2(err.fd[1], 2);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);  // the daemon blocks SIGTERM in its threads
    ::execvp(args[0], args.data());
    const int code = errno;
    [[maybe_unused]] const auto written = ::write(exec_error.fd[1], &code, sizeof code);
    ::_exit(127);
  }
  out.close_end(1);
  err.close_end(1);
  exec_error.close_end(1);

  const auto deadline = Clock::now() + timeout;
  pollfd fds[2] = {{out.fd[0], POLLIN, 0}, {err.fd[0], POLLIN, 0}};
  std::string* sinks[2] = {&outcome.out, &outcome.err};
  int open_streams = 2;
  while (open_streams > 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (left.count() <= 0) {
      outcome.timed_out = true;
      ::kill(pid, SIGKILL);
      break;
    }
    const int ready = ::poll(fds, 2, static_cast<int>(left.count()));
    if (ready < 0 && errno != EINTR) {
      outcome.failure = errno_text("poll");
      ::kill(pid, SIGKILL);
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || (fds[i].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
      char buffer[4096];
      const auto got = ::read(fds[i].fd, buffer, sizeof buffer);
      if (got > 0) {
        const auto room = kMaxOutput - std::min(kMaxOutput, sinks[i]->size());
        sinks[i]->append(buffer, std::min(static_cast<std::size_t>(got), room));
      } else if (got == 0 || errno != EINTR) {
        fds[i].fd = -1;
        --open_streams;
      }
    }
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      if (outcome.failure.empty()) outcome.failure = errno_text("waitpid");
      return outcome;
    }
  }
  int exec_errno = 0;
  if (::read(exec_error.fd[0], &exec_errno, sizeof exec_errno) == sizeof exec_errno) {
    outcome.failure = "cannot run " + argv[0] + ": " + std::strerror(exec_errno);
    return outcome;
  }
  if (WIFEXITED(status)) outcome.exit_status = WEXITSTATUS(status);
  return outcome;
}

}  // namespace liqdem::service
