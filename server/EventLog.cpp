#include "server/EventLog.hpp"

#include <ctime>
#include <iostream>
#include <mutex>

namespace liqdem::service {

void log_event(std::string_view message) {
  static std::mutex mutex;
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", &utc);
  std::lock_guard lock(mutex);
  std::cerr << "liqdemd " << stamp << ' ' << message << '\n';
}

}  // namespace liqdem::service
