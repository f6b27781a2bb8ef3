#pragma once
// liqdemd put together: the locked data folder, the queue (with jobs a stopped daemon left
// running put back), the workers and the HTTP API serving on its own thread.
#include <memory>
#include <thread>

#include "core/run/CaseRunner.hpp"
#include "core/sweep/SweepTable.hpp"
#include "server/DaemonConfig.hpp"
#include "server/ExclusiveFileLock.hpp"
#include "server/ResultFolder.hpp"
#include "server/ResultSeriesJson.hpp"
#include "server/http/ApiServer.hpp"
#include "server/http/SweepRoutes.hpp"
#include "server/queue/JobQueue.hpp"
#include "server/queue/SweepStore.hpp"
#include "server/workers/JobExecutor.hpp"

namespace liqdem::service {

class Daemon {
 public:
  // Serving once the constructor returns. Throws if the data folder is in use, the database
  // cannot be opened or the address cannot be bound.
  Daemon(const DaemonConfig& config, CaseRunner& runner,
         SeriesReader series_reader = read_result_series, ResultViewReaders view_readers = {},
         DiagnosticsReader diagnostics_reader = read_result_diagnostics);
  ~Daemon();
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  int port() const { return port_; }
  const ApiServer& api() const { return api_; }
  // Stops accepting requests, interrupts running jobs and queues them again. Idempotent.
  void stop();

 private:
  DaemonConfig config_;
  std::filesystem::path data_dir_;  // created before the locks
  ExclusiveFileLock data_lock_;
  ExclusiveFileLock db_lock_;
  JobQueue queue_;
  ResultFolder results_;
  std::unique_ptr<JobExecutor> executor_;
  ApiServer api_;
  SweepStore sweeps_;
  SweepRoutes sweep_routes_;
  int port_ = 0;
  std::thread http_thread_;
  bool stopped_ = false;
};

}  // namespace liqdem::service
