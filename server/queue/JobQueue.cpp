#include "server/queue/JobQueue.hpp"

#include <stdexcept>

#include "server/queue/SweepStore.hpp"

namespace liqdem::service {

namespace {

// 1: jobs. 2: attempts (how each run of a job ended) and jobs.idempotency_key. 3: sweeps
// (server/queue/SweepStore.cpp). 4: attempts.slurm_job_id (the batch job of an attempt run by
// the Slurm executor; NULL for in-process runs). An older database is brought up one version at a time, in place.
constexpr int kSchemaVersion = 4;
constexpr const char* kNow = "strftime('%Y-%m-%dT%H:%M:%fZ','now')";

constexpr const char* kJobColumns =
    "id, state, progress, simulated_time, stage, particle_steps_per_second, eta_seconds, error, "
    "depends_on, attempts, cancel_requested, created_at, started_at, finished_at, summary_json, "
    "sweep_id";

std::string with_now(std::string sql) {
  for (auto at = sql.find("NOW"); at != std::string::npos; at = sql.find("NOW", at)) {
    sql.replace(at, 3, kNow);
  }
  return sql;
}

JobRecord read_job(const SqliteStatement& row) {
  JobRecord job;
  job.id = row.column_int(0);
  job.state = parse_job_state(row.column_text(1));
  job.progress = row.column_double(2);
  job.simulated_time = row.column_double(3);
  job.stage = row.column_text(4);
  job.particle_steps_per_second = row.column_double(5);
  job.eta_seconds = row.column_optional_double(6);
  job.error = row.column_text(7);
  job.depends_on = row.column_optional_int(8);
  job.attempts = static_cast<int>(row.column_int(9));
  job.cancel_requested = row.column_int(10) != 0;
  job.created_at = row.column_text(11);
  job.started_at = row.column_text(12);
  job.finished_at = row.column_text(13);
  if (!row.is_null(14)) job.summary = nlohmann::json::parse(row.column_text(14));
  job.sweep_id = row.column_optional_int(15);
  return job;
}

// A running job back to queued, its progress cleared (inside a write transaction).
void put_back(SqliteDatabase& db, JobId id) {
  db.prepare(R"sql(
    UPDATE jobs SET state='queued', progress=0, simulated_time=0, stage='',
                    particle_steps_per_second=0, eta_seconds=NULL, started_at=NULL
    WHERE id=?1 AND state='running')sql")
      .bind(1, id)
      .run();
}

}  // namespace

JobQueue::JobQueue(const std::filesystem::path& db_file, QueueSettings settings)
    : file_(db_file), settings_(settings), db_(db_file, settings.busy_timeout) {
  check_integrity(db_file);
  if (auto mode = db_.prepare("PRAGMA journal_mode=WAL"); !mode.step() || mode.column_text(0) != "wal") {
    throw std::runtime_error("job database " + db_file.string() +
                             " cannot use WAL journal mode (is it on a network file system?)");
  }
  // NORMAL in WAL mode keeps every commit across a process crash (kill -9); only a power loss
  // can drop the last commits.
  db_.execute("PRAGMA synchronous=NORMAL");
  db_.execute("PRAGMA foreign_keys=ON");
  create_schema();
}

void JobQueue::check_integrity(const std::filesystem::path& db_file) {
  std::string verdict;
  try {
    auto check = db_.prepare("PRAGMA quick_check(5)");
    while (check.step()) verdict += (verdict.empty() ? "" : "; ") + check.column_text(0);
  } catch (const SqliteError& error) {
    verdict = error.sqlite_message();
  }
  if (verdict != "ok") {
    throw std::runtime_error("job database " + db_file.string() + " is damaged (PRAGMA quick_check: " +
                             verdict + "); liqdemd does not start on it: restore it from a "
                             "backup, or move it aside to start with an empty queue");
  }
}

template <class Body>
auto JobQueue::write(Body&& body) {
  std::lock_guard lock(write_mutex_);
  SqliteWriteTransaction transaction(db_);
  if constexpr (std::is_void_v<decltype(body())>) {
    body();
    transaction.commit();
  } else {
    auto result = body();
    transaction.commit();
    return result;
  }
}

// Runs body(connection) on an idle read connection, opening one when all are in use, so a read
// never queues behind the writer or another reader.
template <class Body>
auto JobQueue::read(Body&& body) {
  std::unique_ptr<SqliteDatabase> reader;
  {
    std::lock_guard lock(readers_mutex_);
    if (!idle_readers_.empty()) {
      reader = std::move(idle_readers_.back());
      idle_readers_.pop_back();
    }
  }
  if (!reader) {
    reader = std::make_unique<SqliteDatabase>(file_, settings_.busy_timeout);
    reader->execute("PRAGMA query_only=1");
  }
  struct Return {
    JobQueue& queue;
    std::unique_ptr<SqliteDatabase>& reader;
    ~Return() {
      std::lock_guard lock(queue.readers_mutex_);
      queue.idle_readers_.push_back(std::move(reader));
    }
  } give_back{*this, reader};
  return body(*reader);
}

void JobQueue::create_schema() {
  write([&] {
    auto version = db_.prepare("PRAGMA user_version");
    version.step();
    const auto found = version.column_int(0);
    if (found == kSchemaVersion) return;
    if (found > kSchemaVersion) {
      throw std::runtime_error("job database has schema version " + std::to_string(found) +
                               ", this liqdemd reads versions up to " +
                               std::to_string(kSchemaVersion));
    }
    if (found == 0) db_.execute(R"sql(
      CREATE TABLE jobs (
        id INTEGER PRIMARY KEY AUTOINCREMENT,
        case_json TEXT NOT NULL,
        state TEXT NOT NULL DEFAULT 'queued'
          CHECK (state IN ('queued','running','succeeded','failed','cancelled')),
        progress REAL NOT NULL DEFAULT 0,
        simulated_time REAL NOT NULL DEFAULT 0,
        stage TEXT NOT NULL DEFAULT '',
        particle_steps_per_second REAL NOT NULL DEFAULT 0,
        eta_seconds REAL,
        error TEXT NOT NULL DEFAULT '',
        depends_on INTEGER REFERENCES jobs(id),
        attempts INTEGER NOT NULL DEFAULT 0,
        cancel_requested INTEGER NOT NULL DEFAULT 0,
        summary_json TEXT,
        created_at TEXT NOT NULL,
        started_at TEXT,
        finished_at TEXT
      );
      CREATE INDEX jobs_by_state ON jobs(state, id);
      CREATE INDEX jobs_by_dependency ON jobs(depends_on);
    )sql");
    // Version 1 to 2. A job running at the upgrade gets one attempt, still running.
    if (found < 2) db_.execute(R"sql(
      ALTER TABLE jobs ADD COLUMN idempotency_key TEXT;
      CREATE UNIQUE INDEX jobs_by_idempotency_key ON jobs(idempotency_key);
      CREATE TABLE attempts (
        job_id INTEGER NOT NULL REFERENCES jobs(id),
        number INTEGER NOT NULL,
        started_at TEXT NOT NULL,
        ended_at TEXT,
        outcome TEXT NOT NULL DEFAULT 'running'
          CHECK (outcome IN ('running','succeeded','failed','cancelled','shutdown','crashed')),
        PRIMARY KEY (job_id, number)
      );
      INSERT INTO attempts(job_id, number, started_at)
        SELECT id, attempts, coalesce(started_at, created_at) FROM jobs WHERE state='running';
    )sql");
    if (found < 3) add_sweep_tables(db_);  // version 2 to 3
    if (found < 4) db_.execute("ALTER TABLE attempts ADD COLUMN slurm_job_id INTEGER");
    db_.execute("PRAGMA user_version=" + std::to_string(kSchemaVersion));
  });
}

JobId JobQueue::submit(const nlohmann::json& case_json, std::optional<JobId> depends_on) {
  return submit(case_json, depends_on, "").id;
}

SubmitOutcome JobQueue::submit(const nlohmann::json& case_json, std::optional<JobId> depends_on,
                               const std::string& idempotency_key) {
  const auto text = case_json.dump();
  return write([&]() -> SubmitOutcome {
    if (!idempotency_key.empty()) {
      auto earlier = db_.prepare("SELECT id, case_json FROM jobs WHERE idempotency_key=?1");
      earlier.bind(1, idempotency_key);
      if (earlier.step()) {
        if (earlier.column_text(1) != text) {
          throw IdempotencyKeyReused("Idempotency-Key " + idempotency_key +
                                     " was used for job " + std::to_string(earlier.column_int(0)) +
                                     " with a different case");
        }
        return {earlier.column_int(0), false};
      }
    }
    auto insert = db_.prepare(
        with_now("INSERT INTO jobs(case_json, depends_on, idempotency_key, created_at) "
                 "VALUES(?1, ?2, ?3, NOW) RETURNING id"));
    insert.bind(1, text).bind(2, depends_on);
    if (!idempotency_key.empty()) insert.bind(3, idempotency_key);
    insert.step();
    const JobId id = insert.column_int(0);
    insert.run();
    if (depends_on) fail_jobs_with_dead_dependency();
    return {id, true};
  });
}

std::optional<JobRecord> JobQueue::find(JobId id) {
  return read([&](SqliteDatabase& db) -> std::optional<JobRecord> {
    auto select = db.prepare(std::string("SELECT ") + kJobColumns + " FROM jobs WHERE id=?1");
    select.bind(1, id);
    if (!select.step()) return std::nullopt;
    return read_job(select);
  });
}

std::optional<nlohmann::json> JobQueue::case_of(JobId id) {
  return read([&](SqliteDatabase& db) -> std::optional<nlohmann::json> {
    auto select = db.prepare("SELECT case_json FROM jobs WHERE id=?1");
    select.bind(1, id);
    if (!select.step()) return std::nullopt;
    return nlohmann::json::parse(select.column_text(0));
  });
}

std::vector<JobRecord> JobQueue::list(std::optional<JobState> state, int limit, int offset) {
  return read([&](SqliteDatabase& db) {
    auto select = db.prepare(std::string("SELECT ") + kJobColumns +
                              " FROM jobs WHERE ?1 IS NULL OR state=?1 "
                              "ORDER BY id DESC LIMIT ?2 OFFSET ?3");
    if (state) select.bind(1, to_string(*state));
    select.bind(2, std::int64_t{limit}).bind(3, std::int64_t{offset});
    std::vector<JobRecord> jobs;
    while (select.step()) jobs.push_back(read_job(select));
    return jobs;
  });
}

std::int64_t JobQueue::count(std::optional<JobState> state) {
  return read([&](SqliteDatabase& db) {
    auto select = db.prepare("SELECT count(*) FROM jobs WHERE ?1 IS NULL OR state=?1");
    if (state) select.bind(1, to_string(*state));
    select.step();
    return select.column_int(0);
  });
}

std::map<JobState, std::int64_t> JobQueue::count_by_state() {
  return read([&](SqliteDatabase& db) {
    std::map<JobState, std::int64_t> counts;
    for (auto state : {JobState::queued, JobState::running, JobState::succeeded,
                       JobState::failed, JobState::cancelled}) {
      counts[state] = 0;
    }
    auto select = db.prepare("SELECT state, count(*) FROM jobs GROUP BY state");
    while (select.step()) counts[parse_job_state(select.column_text(0))] = select.column_int(1);
    return counts;
  });
}

std::optional<ClaimedJob> JobQueue::claim_next() {
  return write([&]() -> std::optional<ClaimedJob> {
    auto claim = db_.prepare(with_now(R"sql(
      UPDATE jobs SET state='running', attempts=attempts+1, started_at=NOW, progress=0,
                      simulated_time=0, stage='', particle_steps_per_second=0, eta_seconds=NULL
      WHERE state='queued' AND id=(
        SELECT j.id FROM jobs j LEFT JOIN jobs d ON d.id=j.depends_on
        WHERE j.state='queued' AND (j.depends_on IS NULL OR d.state='succeeded')
        ORDER BY j.id LIMIT 1)
      RETURNING id, case_json, depends_on, attempts)sql"));
    if (!claim.step()) return std::nullopt;
    ClaimedJob job{claim.column_int(0), nlohmann::json::parse(claim.column_text(1)),
                   claim.column_optional_int(2), static_cast<int>(claim.column_int(3))};
    claim.run();
    db_.prepare(with_now("INSERT OR REPLACE INTO attempts(job_id, number, started_at) "
                         "VALUES(?1, ?2, NOW)"))
        .bind(1, job.id)
        .bind(2, std::int64_t{job.attempts})
        .run();
    return job;
  });
}

bool JobQueue::report_progress(JobId id, const RunProgress& progress) {
  return write([&] {
    auto update = db_.prepare(R"sql(
      UPDATE jobs SET progress=?2, simulated_time=?3, stage=?4, particle_steps_per_second=?5,
                      eta_seconds=?6
      WHERE id=?1 AND state='running' RETURNING cancel_requested)sql");
    update.bind(1, id)
        .bind(2, progress.fraction)
        .bind(3, progress.simulated_time)
        .bind(4, progress.stage)
        .bind(5, progress.particle_steps_per_second)
        .bind(6, progress.eta_seconds);
    if (!update.step()) return false;
    const bool cancel = update.column_int(0) != 0;
    update.run();
    return cancel;
  });
}

bool JobQueue::cancel_requested(JobId id) {
  return read([&](SqliteDatabase& db) {
    auto select = db.prepare("SELECT cancel_requested FROM jobs WHERE id=?1");
    select.bind(1, id);
    return select.step() && select.column_int(0) != 0;
  });
}

void JobQueue::finish_succeeded(JobId id, const RunSummary& summary, const RunProgress& last) {
  const nlohmann::json summary_json{
      {"wall_seconds", summary.wall_seconds},
      {"steps", summary.steps},
      {"particle_steps_per_second", summary.particle_steps_per_second},
      {"liquefied", summary.liquefied}};
  write([&] {
    db_.prepare(with_now(R"sql(
      UPDATE jobs SET state='succeeded', progress=1, eta_seconds=0, summary_json=?2,
                      simulated_time=?3, stage=?4, particle_steps_per_second=?5, finished_at=NOW
      WHERE id=?1 AND state='running')sql"))
        .bind(1, id)
        .bind(2, summary_json.dump())
        .bind(3, last.simulated_time)
        .bind(4, last.stage)
        .bind(5, last.particle_steps_per_second)
        .run();
    end_attempt(id, "succeeded");
  });
}

void JobQueue::finish(JobId id, JobState state, const std::string& error) {
  write([&] {
    db_.prepare(with_now(R"sql(
      UPDATE jobs SET state=?2, error=?3, eta_seconds=NULL, finished_at=NOW
      WHERE id=?1 AND state='running')sql"))
        .bind(1, id)
        .bind(2, to_string(state))
        .bind(3, error)
        .run();
    end_attempt(id, state == JobState::failed ? "failed" : "cancelled");
    fail_jobs_with_dead_dependency();
  });
}

void JobQueue::end_attempt(JobId id, const char* outcome) {
  db_.prepare(with_now("UPDATE attempts SET outcome=?2, ended_at=NOW "
                       "WHERE job_id=?1 AND outcome='running'"))
      .bind(1, id)
      .bind(2, std::string_view(outcome))
      .run();
}

std::vector<std::string> JobQueue::attempt_outcomes(JobId id) {
  return read([&](SqliteDatabase& db) {
    auto select = db.prepare("SELECT outcome FROM attempts WHERE job_id=?1 ORDER BY number");
    select.bind(1, id);
    std::vector<std::string> outcomes;
    while (select.step()) outcomes.push_back(select.column_text(0));
    return outcomes;
  });
}

std::vector<RunningAttempt> JobQueue::running_attempts() {
  return read([&](SqliteDatabase& db) {
    auto select = db.prepare(R"sql(
      SELECT j.id, j.attempts, a.slurm_job_id, j.depends_on, j.cancel_requested
      FROM jobs j LEFT JOIN attempts a ON a.job_id=j.id AND a.number=j.attempts
      WHERE j.state='running' ORDER BY j.id)sql");
    std::vector<RunningAttempt> running;
    while (select.step()) {
      running.push_back({select.column_int(0), static_cast<int>(select.column_int(1)),
                         select.column_optional_int(2), select.column_optional_int(3),
                         select.column_int(4) != 0});
    }
    return running;
  });
}

void JobQueue::record_slurm_job(JobId id, int attempt, std::int64_t slurm_job_id) {
  write([&] {
    db_.prepare("UPDATE attempts SET slurm_job_id=?3 WHERE job_id=?1 AND number=?2")
        .bind(1, id)
        .bind(2, std::int64_t{attempt})
        .bind(3, slurm_job_id)
        .run();
  });
}

std::int64_t JobQueue::count_running_in_slurm() {
  return read([&](SqliteDatabase& db) {
    auto select = db.prepare(R"sql(
      SELECT count(*) FROM jobs j JOIN attempts a ON a.job_id=j.id AND a.number=j.attempts
      WHERE j.state='running' AND a.slurm_job_id IS NOT NULL)sql");
    select.step();
    return select.column_int(0);
  });
}

bool JobQueue::end_crashed_attempt(JobId id, int max_crashes, const std::string& why) {
  return write([&] {
    end_attempt(id, "crashed");
    auto crashes = db_.prepare(
        "SELECT count(*) FROM attempts WHERE job_id=?1 AND outcome='crashed'");
    crashes.bind(1, id);
    crashes.step();
    if (crashes.column_int(0) >= max_crashes) {
      db_.prepare(with_now("UPDATE jobs SET state='failed', error=?2, eta_seconds=NULL, "
                           "finished_at=NOW WHERE id=?1 AND state='running'"))
          .bind(1, id)
          .bind(2, why + "; that is " + std::to_string(crashes.column_int(0)) +
                       " attempts cut off, the limit (--max-attempts), so it is not run again")
          .run();
      fail_jobs_with_dead_dependency();
      return false;
    }
    put_back(db_, id);
    return true;
  });
}

void JobQueue::finish_failed(JobId id, const std::string& error) {
  finish(id, JobState::failed, error);
}

void JobQueue::finish_cancelled(JobId id) { finish(id, JobState::cancelled, ""); }

void JobQueue::requeue(JobId id) {
  write([&] {
    put_back(db_, id);
    end_attempt(id, "shutdown");
  });
}

CancelOutcome JobQueue::request_cancel(JobId id) {
  return write([&] {
    auto select = db_.prepare("SELECT state FROM jobs WHERE id=?1");
    select.bind(1, id);
    if (!select.step()) return CancelOutcome::not_found;
    const auto state = parse_job_state(select.column_text(0));
    if (state == JobState::queued) {
      db_.prepare(with_now("UPDATE jobs SET state='cancelled', cancel_requested=1, "
                           "finished_at=NOW WHERE id=?1"))
          .bind(1, id)
          .run();
      fail_jobs_with_dead_dependency();
      return CancelOutcome::cancelled;
    }
    if (state == JobState::running) {
      db_.prepare("UPDATE jobs SET cancel_requested=1 WHERE id=?1").bind(1, id).run();
      return CancelOutcome::cancelling;
    }
    return CancelOutcome::already_finished;
  });
}

RecoveryReport JobQueue::recover_interrupted(int max_crashes) {
  return write([&] {
    RecoveryReport report;
    db_.prepare(with_now(R"sql(
      UPDATE attempts SET outcome='crashed', ended_at=NOW
      WHERE outcome='running' AND job_id IN (SELECT id FROM jobs WHERE state='running'))sql"))
        .run();
    db_.prepare(with_now("UPDATE jobs SET state='cancelled', finished_at=NOW "
                         "WHERE state='running' AND cancel_requested=1"))
        .run();
    report.cancelled = db_.changes();
    db_.prepare(with_now(R"sql(
      UPDATE jobs SET state='failed', finished_at=NOW,
        error='the daemon stopped without finishing it (a crash or kill, not a clean shutdown) '
              || crashes || ' times while it ran; the limit is ' || ?1
              || ' (--max-attempts), so it is not run again'
      FROM (SELECT job_id, count(*) AS crashes FROM attempts WHERE outcome='crashed'
            GROUP BY job_id) AS c
      WHERE jobs.id=c.job_id AND jobs.state='running' AND c.crashes>=?1)sql"))
        .bind(1, std::int64_t{max_crashes})
        .run();
    report.failed = db_.changes();
    db_.prepare(R"sql(
      UPDATE jobs SET state='queued', progress=0, simulated_time=0, stage='',
                      particle_steps_per_second=0, eta_seconds=NULL, started_at=NULL
      WHERE state='running')sql")
        .run();
    report.requeued = db_.changes();
    fail_jobs_with_dead_dependency();
    return report;
  });
}

void JobQueue::fail_jobs_with_dead_dependency() {
  auto fail_round = db_.prepare(with_now(R"sql(
    UPDATE jobs SET state='failed', finished_at=NOW,
      error=(SELECT 'starts from job ' || d.id || ', which ' ||
                    CASE d.state WHEN 'cancelled' THEN 'was cancelled' ELSE 'failed' END
             FROM jobs d WHERE d.id=jobs.depends_on)
    WHERE state='queued' AND depends_on IN
      (SELECT id FROM jobs WHERE state IN ('failed','cancelled')))sql"));
  // Each round fails one more generation of a chain; a chain has at most as many generations
  // as there are jobs, and each round fails at least one job or ends the loop.
  while (true) {
    fail_round.run();
    if (db_.changes() == 0) break;
    fail_round.reset();
  }
}

}  // namespace liqdem::service
