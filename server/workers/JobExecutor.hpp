#pragma once
// What runs the queue's jobs: the in-process WorkerPool, or the SlurmExecutor, which hands each
// job to Slurm as a batch job. The HTTP routes and the daemon see only this.
#include <string>

#include "server/queue/Job.hpp"

namespace liqdem::service {

class JobExecutor {
 public:
  virtual ~JobExecutor() = default;
  // At start-up, before start(): settles the jobs a stopped daemon left running (the worker
  // pool queues them again; the Slurm executor re-attaches to their batch jobs). max_attempts:
  // runs cut off by a crash or node failure after which a job is failed. Returns a sentence
  // for the event log, empty when there was nothing to do.
  virtual std::string recover(int max_attempts) = 0;
  virtual void start() = 0;
  // Look at the queue now (a job was submitted or finished).
  virtual void wake() = 0;
  // A cancel is recorded in the queue for this running job: stop its run.
  virtual void interrupt(JobId id) = 0;
  // Stops taking jobs; returns once the executor's threads have ended. What becomes of running
  // jobs is the executor's (see each). Idempotent.
  virtual void stop() = 0;
  // How many jobs run at once.
  virtual int capacity() const = 0;
  virtual std::string name() const = 0;  // "workers" or "slurm"
};

}  // namespace liqdem::service
