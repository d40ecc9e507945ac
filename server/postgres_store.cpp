#include "postgres_store.hpp"

#include <spdlog/spdlog.h>

#include <limits>
#include <utility>

#include "store_sql.hpp"

namespace grainstorm::server {
namespace {

using namespace store_sql;

constexpr int kSchemaVersion = 1;

// One statement per element: a multi-statement string cannot take parameters, and the schema is
// applied under an advisory lock so that daemons starting together do not race on it.
constexpr const char* kSchema[] = {
    R"sql(CREATE TABLE IF NOT EXISTS jobs (
  id TEXT PRIMARY KEY,
  ord BIGINT NOT NULL UNIQUE,
  priority INTEGER NOT NULL,
  state TEXT NOT NULL,
  name TEXT NOT NULL,
  scene TEXT NOT NULL,
  submitted_at DOUBLE PRECISION NOT NULL,
  started_at DOUBLE PRECISION,
  finished_at DOUBLE PRECISION,
  steps_done BIGINT NOT NULL DEFAULT 0,
  steps_total BIGINT NOT NULL,
  frames BIGINT NOT NULL DEFAULT 0,
  attempts INTEGER NOT NULL DEFAULT 0,
  error TEXT NOT NULL DEFAULT '',
  summary TEXT NOT NULL DEFAULT '',
  crashes INTEGER NOT NULL DEFAULT 0,
  resumed_from_step BIGINT,
  owner TEXT,
  lease_until DOUBLE PRECISION,
  cancel_requested BOOLEAN NOT NULL DEFAULT false,
  batch TEXT,
  batch_index BIGINT NOT NULL DEFAULT 0))sql",
    "CREATE INDEX IF NOT EXISTS jobs_by_batch ON jobs (batch, batch_index) WHERE batch IS NOT NULL",
    R"sql(CREATE TABLE IF NOT EXISTS batches (
  id TEXT PRIMARY KEY,
  spec TEXT NOT NULL,
  submitted_at DOUBLE PRECISION NOT NULL))sql",
    "CREATE SEQUENCE IF NOT EXISTS jobs_ord",
    "CREATE INDEX IF NOT EXISTS jobs_by_state ON jobs (state, ord)",
    "CREATE INDEX IF NOT EXISTS jobs_queued ON jobs (priority DESC, ord) WHERE state = 'queued'",
    "CREATE INDEX IF NOT EXISTS jobs_by_owner ON jobs (owner) WHERE state = 'running'",
    R"sql(CREATE TABLE IF NOT EXISTS frames (
  job_id TEXT NOT NULL,
  seq BIGINT NOT NULL,
  body TEXT NOT NULL,
  PRIMARY KEY (job_id, seq)))sql",
    R"sql(CREATE TABLE IF NOT EXISTS checkpoints (
  job_id TEXT PRIMARY KEY,
  step BIGINT NOT NULL,
  frames BIGINT NOT NULL,
  body BYTEA NOT NULL))sql",
    "CREATE TABLE IF NOT EXISTS schema_version (version INTEGER NOT NULL)",
};

// The database's clock, so that the daemons' clocks need not agree for leases to hold.
constexpr const char* kNow = "extract(epoch FROM clock_timestamp())::double precision";

constexpr std::size_t kIdleConnections = 8;

JobRecord read_record(const pg::Result& r, int row) {
  JobRecord job;
  job.id = r.text(row, 0);
  job.order = r.int64(row, 1);
  job.priority = static_cast<int>(r.int64(row, 2));
  job.state = parse_state(r.text(row, 3)).value_or(JobState::failed);
  job.name = r.text(row, 4);
  job.submitted_at = r.real(row, 5);
  job.started_at = r.optional_real(row, 6);
  job.finished_at = r.optional_real(row, 7);
  job.steps_done = r.int64(row, 8);
  job.steps_total = r.int64(row, 9);
  job.frames = r.int64(row, 10);
  job.attempts = static_cast<int>(r.int64(row, 11));
  job.error = r.text(row, 12);
  job.resumed_from_step = r.optional_int64(row, 13);
  job.scene = r.text(row, 14);
  job.summary = r.text(row, 15);
  job.batch = r.text(row, 16);  // "" for NULL
  job.batch_index = r.int64(row, 17);
  return job;
}

std::optional<JobCheckpoint> read_checkpoint(pg::Connection& db, std::string_view id) {
  const pg::Result r =
      db.exec("SELECT step, frames, body FROM checkpoints WHERE job_id = $1", pg::Params().add(id));
  if (r.rows() == 0) return std::nullopt;
  return JobCheckpoint{r.int64(0, 0), r.int64(0, 1), r.bytes(0, 2)};
}

std::string sql(std::string_view a, std::string_view b = {}, std::string_view c = {}) {
  return std::string(a) + std::string(b) + std::string(c);
}

}  // namespace

std::optional<StoreEvent> StoreEvent::parse(std::string_view payload) {
  std::vector<std::string> parts;
  std::size_t from = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t space = payload.find(' ', from);
    if (space == std::string_view::npos) return std::nullopt;
    parts.emplace_back(payload.substr(from, space - from));
    from = space + 1;
  }
  StoreEvent event;
  const std::string& kind = parts[0];
  if (kind == "q") {
    event.kind = Kind::queued;
  } else if (kind == "f") {
    event.kind = Kind::frame;
  } else if (kind == "s") {
    event.kind = Kind::state;
  } else if (kind == "c") {
    event.kind = Kind::cancel;
  } else {
    return std::nullopt;
  }
  event.origin = parts[1];
  event.arg = parts[2];
  event.job_id = std::string(payload.substr(from));
  return event;
}

// A pooled connection for one read or one write.
class PostgresStore::Borrowed {
 public:
  explicit Borrowed(const PostgresStore& store) : store_(store), db_(store.take()) {}
  ~Borrowed() {
    if (db_->ok()) store_.give_back(std::move(db_));
  }
  Borrowed(const Borrowed&) = delete;
  Borrowed& operator=(const Borrowed&) = delete;
  pg::Connection& db() const { return *db_; }

 private:
  const PostgresStore& store_;
  std::unique_ptr<pg::Connection> db_;
};

PostgresStore::PostgresStore(std::string url, std::string owner, double lease_seconds)
    : url_(std::move(url)), owner_(std::move(owner)), lease_seconds_(lease_seconds) {
  migrate();
  watch_.set_check("skipped");
}

void PostgresStore::migrate() {
  const Borrowed b(*this);
  pg::Transaction tx(b.db());
  b.db().exec("SELECT pg_advisory_xact_lock(7878)");
  for (const char* statement : kSchema) b.db().exec(statement);
  const pg::Result v = b.db().exec("SELECT COALESCE(MAX(version), 0) FROM schema_version");
  if (v.int64(0, 0) > kSchemaVersion) {
    throw pg::Error("XX000", "the database holds a newer grainstorm schema (" + v.text(0, 0) +
                                 ") than this daemon knows (" + std::to_string(kSchemaVersion) +
                                 ")");
  }
  if (v.int64(0, 0) < kSchemaVersion) {
    b.db().exec("DELETE FROM schema_version");
    b.db().exec("INSERT INTO schema_version VALUES ($1)", pg::Params().add(kSchemaVersion));
  }
  tx.commit();
}

std::unique_ptr<pg::Connection> PostgresStore::take() const {
  {
    std::lock_guard lock(pool_mutex_);
    if (!idle_.empty()) {
      auto db = std::move(idle_.back());
      idle_.pop_back();
      return db;
    }
  }
  return std::make_unique<pg::Connection>(url_);
}

void PostgresStore::give_back(std::unique_ptr<pg::Connection> db) const {
  std::lock_guard lock(pool_mutex_);
  if (idle_.size() < kIdleConnections) idle_.push_back(std::move(db));
}

void PostgresStore::write(const std::function<void(pg::Connection&)>& body) {
  try {
    const Borrowed b(*this);
    pg::Transaction tx(b.db());
    body(b.db());
    tx.commit();
  } catch (const pg::Error& e) {
    if (!e.transient()) throw;
    throw watch_.refused(e.what());
  }
  watch_.committed();
}

void PostgresStore::notify(pg::Connection& db, char kind, std::string_view arg,
                           std::string_view id) const {
  db.exec("SELECT pg_notify($1, $2)",
          pg::Params().add(kChannel).add(
              sql(std::string(1, kind) + " " + owner_ + " ", std::string(arg) + " ", id)));
}

void PostgresStore::hold(pg::Connection& db, std::string_view id) const {
  const pg::Result r =
      db.exec("SELECT 1 FROM jobs WHERE id = $1 AND owner = $2 AND state = 'running' FOR UPDATE",
              pg::Params().add(id).add(owner_));
  if (r.rows() == 0) {
    throw LeaseLost("job " + std::string(id) +
                    " is no longer this daemon's: its lease expired and it was queued again");
  }
}

std::optional<JobRecord> PostgresStore::find(std::string_view id) const {
  const Borrowed b(*this);
  const pg::Result r = b.db().exec(sql(kAll, "WHERE id = $1").c_str(), pg::Params().add(id));
  if (r.rows() == 0) return std::nullopt;
  return read_record(r, 0);
}

std::optional<JobRecord> PostgresStore::status(std::string_view id) const {
  const Borrowed b(*this);
  const pg::Result r = b.db().exec(sql(kLight, "WHERE id = $1").c_str(), pg::Params().add(id));
  if (r.rows() == 0) return std::nullopt;
  return read_record(r, 0);
}

JobStore::Page PostgresStore::list(std::optional<JobState> state, std::int64_t limit,
                                   std::optional<std::int64_t> before) const {
  const Borrowed b(*this);
  pg::Params params;
  if (state) {
    params.add(to_string(*state));
  } else {
    params.add(std::optional<std::int64_t>());
  }
  params.add(before.value_or(std::numeric_limits<std::int64_t>::max())).add(limit + 1);
  const pg::Result r = b.db().exec(
      sql(kLight, "WHERE ($1::text IS NULL OR state = $1) AND ord < $2 ORDER BY ord DESC LIMIT $3")
          .c_str(),
      params);
  Page page;
  for (int i = 0; i < r.rows(); ++i) page.jobs.push_back(read_record(r, i));
  if (static_cast<std::int64_t>(page.jobs.size()) > limit) {
    page.jobs.pop_back();
    page.next = page.jobs.back().order;
  }
  return page;
}

std::vector<StoredFrame> PostgresStore::frames(std::string_view id, std::int64_t from_seq,
                                               std::int64_t max_count,
                                               std::size_t max_bytes) const {
  const Borrowed b(*this);
  const pg::Result r = b.db().exec(
      "SELECT seq, body FROM frames WHERE job_id = $1 AND seq >= $2 ORDER BY seq LIMIT $3",
      pg::Params().add(id).add(from_seq).add(max_count));
  std::vector<StoredFrame> frames;
  std::size_t bytes = 0;
  for (int i = 0; i < r.rows(); ++i) {
    StoredFrame frame{r.int64(i, 0), r.text(i, 1)};
    bytes += frame.json.size();
    if (!frames.empty() && bytes > max_bytes) break;
    frames.push_back(std::move(frame));
  }
  return frames;
}

std::vector<JobRecord> PostgresStore::unfinished() const {
  const Borrowed b(*this);
  const pg::Result r =
      b.db().exec(sql(kLight, "WHERE state IN ('queued', 'running') ORDER BY ord").c_str());
  std::vector<JobRecord> jobs;
  for (int i = 0; i < r.rows(); ++i) jobs.push_back(read_record(r, i));
  return jobs;
}

std::int64_t PostgresStore::count(JobState state) const {
  const Borrowed b(*this);
  return b.db()
      .exec("SELECT COUNT(*) FROM jobs WHERE state = $1", pg::Params().add(to_string(state)))
      .int64(0, 0);
}

std::int64_t PostgresStore::insert(const JobRecord& job) {
  std::int64_t order = 0;
  write([&](pg::Connection& db) {
    order = insert_job(db, job);
    notify(db, 'q', "-", "-");
  });
  return order;
}

// Inside a write: the next of the shared sequence, and a batch column NULL for a job of no batch.
std::int64_t PostgresStore::insert_job(pg::Connection& db, const JobRecord& job) {
  return db
      .exec(
          "INSERT INTO jobs (id, ord, priority, state, name, scene, submitted_at, steps_total, "
          "batch, batch_index) VALUES ($1, nextval('jobs_ord'), $2, $3, $4, $5, $6, $7, "
          "NULLIF($8, ''), $9) RETURNING ord",
          pg::Params()
              .add(job.id)
              .add(job.priority)
              .add(to_string(job.state))
              .add(job.name)
              .add(job.scene)
              .add(job.submitted_at)
              .add(job.steps_total)
              .add(job.batch)
              .add(job.batch_index))
      .int64(0, 0);
}

std::vector<std::int64_t> PostgresStore::insert_batch(std::string_view id, std::string_view spec,
                                                      double now,
                                                      const std::vector<JobRecord>& jobs) {
  std::vector<std::int64_t> orders;
  write([&](pg::Connection& db) {
    db.exec("INSERT INTO batches (id, spec, submitted_at) VALUES ($1, $2, $3)",
            pg::Params().add(id).add(spec).add(now));
    for (const JobRecord& job : jobs) orders.push_back(insert_job(db, job));
    notify(db, 'q', "-", "-");
  });
  return orders;
}

std::optional<std::string> PostgresStore::batch(std::string_view id) const {
  const Borrowed b(*this);
  const pg::Result r = b.db().exec("SELECT spec FROM batches WHERE id = $1", pg::Params().add(id));
  if (r.rows() == 0) return std::nullopt;
  return r.text(0, 0);
}

std::vector<JobRecord> PostgresStore::batch_jobs(std::string_view id) const {
  const Borrowed b(*this);
  const pg::Result r = b.db().exec(sql(kRuns, "WHERE batch = $1 ORDER BY batch_index").c_str(),
                                   pg::Params().add(id));
  std::vector<JobRecord> jobs;
  for (int i = 0; i < r.rows(); ++i) jobs.push_back(read_record(r, i));
  return jobs;
}

std::optional<JobCheckpoint> PostgresStore::start_claimed(pg::Connection& db, std::string_view id,
                                                          double now) {
  std::optional<JobCheckpoint> checkpoint = read_checkpoint(db, id);
  const std::int64_t frames = checkpoint ? checkpoint->frames : 0;
  const std::int64_t step = checkpoint ? checkpoint->step : 0;
  db.exec("DELETE FROM frames WHERE job_id = $1 AND seq >= $2", pg::Params().add(id).add(frames));
  db.exec(sql("UPDATE jobs SET state = 'running', started_at = $1, steps_done = $2, frames = $3, "
              "attempts = attempts + 1, resumed_from_step = $4, owner = $5, lease_until = ",
              kNow, " + $6 WHERE id = $7")
              .c_str(),
          pg::Params()
              .add(now)
              .add(step)
              .add(frames)
              .add(checkpoint ? std::optional(step) : std::nullopt)
              .add(owner_)
              .add(lease_seconds_)
              .add(id));
  notify(db, 's', "running", id);
  return checkpoint;
}

std::optional<JobCheckpoint> PostgresStore::start(std::string_view id, double now) {
  std::optional<JobCheckpoint> checkpoint;
  write([&](pg::Connection& db) {
    db.exec("SELECT 1 FROM jobs WHERE id = $1 FOR UPDATE", pg::Params().add(id));
    checkpoint = start_claimed(db, id, now);
  });
  return checkpoint;
}

std::optional<PostgresStore::Claim> PostgresStore::claim(double now) {
  std::optional<Claim> claim;
  write([&](pg::Connection& db) {
    const pg::Result next = db.exec(
        "SELECT id FROM jobs WHERE state = 'queued' ORDER BY priority DESC, ord LIMIT 1 "
        "FOR UPDATE SKIP LOCKED");
    if (next.rows() == 0) return;
    const std::string id = next.text(0, 0);
    claim = Claim{id, start_claimed(db, id, now)};
  });
  return claim;
}

PostgresStore::Renewal PostgresStore::renew() {
  Renewal renewal;
  write([&](pg::Connection& db) {
    const pg::Result r =
        db.exec(sql("UPDATE jobs SET lease_until = ", kNow,
                    " + $1 WHERE owner = $2 AND state = 'running' RETURNING id, cancel_requested")
                    .c_str(),
                pg::Params().add(lease_seconds_).add(owner_));
    for (int i = 0; i < r.rows(); ++i) {
      renewal.held.push_back(r.text(i, 0));
      if (r.boolean(i, 1)) renewal.cancel_requested.push_back(r.text(i, 0));
    }
  });
  return renewal;
}

PostgresStore::Reaped PostgresStore::reap(int max_crashes, double now, bool mine) {
  Reaped reaped;
  write([&](pg::Connection& db) {
    // A crash after a new checkpoint counts alone: the job got further, so it is not what kills
    // its daemons every time.
    const pg::Result r = db.exec(
        sql("WITH expired AS (SELECT id FROM jobs WHERE state = 'running' AND (lease_until < ",
            kNow,
            " OR ($1 AND owner = $2)) FOR UPDATE SKIP LOCKED) "
            "UPDATE jobs SET crashes = CASE WHEN COALESCE((SELECT step FROM checkpoints WHERE "
            "job_id = jobs.id), 0) > COALESCE(resumed_from_step, 0) THEN 1 ELSE crashes + 1 END, "
            "owner = NULL, lease_until = NULL FROM expired WHERE jobs.id = expired.id "
            "RETURNING jobs.id, jobs.crashes, jobs.cancel_requested")
            .c_str(),
        pg::Params().add(mine ? "true" : "false").add(owner_));
    const std::string why = "grainstormd stopped without a shutdown " +
                            std::to_string(max_crashes) +
                            " time(s) while running this job (the job may be what kills it); it "
                            "is not run again";
    for (int i = 0; i < r.rows(); ++i) {
      const std::string id = r.text(i, 0);
      JobState state = JobState::queued;
      if (r.boolean(i, 2)) {
        state = JobState::cancelled;
        reaped.cancelled.push_back(id);
      } else if (r.int64(i, 1) >= max_crashes) {
        state = JobState::failed;
        reaped.failed.push_back(id);
      } else {
        reaped.requeued.push_back(id);
      }
      const bool ends = state != JobState::queued;
      db.exec(
          "UPDATE jobs SET state = $1, started_at = CASE WHEN $2 THEN started_at END, "
          "finished_at = CASE WHEN $2 THEN $3::double precision END, error = $4 WHERE id = $5",
          pg::Params()
              .add(to_string(state))
              .add(ends ? "true" : "false")
              .add(now)
              .add(state == JobState::failed ? why : "")
              .add(id));
      notify(db, 's', to_string(state), id);
    }
    if (!reaped.requeued.empty()) notify(db, 'q', "-", "-");
  });
  return reaped;
}

// A daemon that starts under a name has outlived the one before it of that name: what that one
// left running is queued again now, not once its lease expires.
std::vector<std::string> PostgresStore::recover(int max_crashes, double now) {
  return reap(max_crashes, now, true).failed;
}

PostgresStore::CancelOutcome PostgresStore::cancel(std::string_view id, double now,
                                                   std::int64_t keep) {
  CancelOutcome outcome = CancelOutcome::finished;
  write([&](pg::Connection& db) {
    if (db.exec("UPDATE jobs SET state = 'cancelled', finished_at = $1 WHERE id = $2 AND state = "
                "'queued'",
                pg::Params().add(now).add(id))
            .affected() > 0) {
      outcome = CancelOutcome::cancelled;
      notify(db, 's', "cancelled", id);
      if (keep > 0) prune_or_not(db, keep);
    } else if (db.exec("UPDATE jobs SET cancel_requested = true WHERE id = $1 AND state = "
                       "'running'",
                       pg::Params().add(id))
                   .affected() > 0) {
      outcome = CancelOutcome::requested;
      notify(db, 'c', "-", id);
    }
  });
  return outcome;
}

void PostgresStore::put_checkpoint(pg::Connection& db, std::string_view id, std::int64_t step,
                                   std::int64_t frames, std::string_view body) {
  db.exec(
      "INSERT INTO checkpoints (job_id, step, frames, body) VALUES ($1, $2, $3, $4) "
      "ON CONFLICT (job_id) DO UPDATE SET step = excluded.step, frames = excluded.frames, "
      "body = excluded.body",
      pg::Params().add(id).add(step).add(frames).add_bytes(body));
}

void PostgresStore::save_checkpoint(std::string_view id, std::int64_t step, std::int64_t frames,
                                    std::string_view body) {
  write([&](pg::Connection& db) {
    hold(db, id);
    put_checkpoint(db, id, step, frames, body);
  });
}

std::optional<JobCheckpoint> PostgresStore::checkpoint(std::string_view id) const {
  const Borrowed b(*this);
  return read_checkpoint(b.db(), id);
}

bool PostgresStore::extend(std::string_view id, std::string_view scene, std::int64_t steps_total) {
  bool extended = false;
  write([&](pg::Connection& db) {
    extended = db.exec(
                     "UPDATE jobs SET state = 'queued', scene = $1, steps_total = $2, "
                     "started_at = NULL, finished_at = NULL, summary = '', error = '', "
                     "cancel_requested = false WHERE id = $3 AND state = 'succeeded' AND "
                     "EXISTS (SELECT 1 FROM checkpoints WHERE job_id = jobs.id)",
                     pg::Params().add(scene).add(steps_total).add(id))
                   .affected() > 0;
    if (extended) {
      notify(db, 's', "queued", id);
      notify(db, 'q', "-", "-");
    }
  });
  return extended;
}

void PostgresStore::add_frame(std::string_view id, std::int64_t seq, std::int64_t step,
                              std::string_view json) {
  write([&](pg::Connection& db) {
    hold(db, id);
    db.exec(
        "INSERT INTO frames (job_id, seq, body) VALUES ($1, $2, $3) "
        "ON CONFLICT (job_id, seq) DO UPDATE SET body = excluded.body",
        pg::Params().add(id).add(seq).add(json));
    db.exec("UPDATE jobs SET steps_done = $1, frames = $2 WHERE id = $3",
            pg::Params().add(step).add(seq + 1).add(id));
    notify(db, 'f', std::to_string(seq), id);
  });
}

std::int64_t PostgresStore::finish(std::string_view id, JobState state, double now,
                                   std::string_view error, std::string_view summary,
                                   std::int64_t keep, const std::optional<JobCheckpoint>& last) {
  std::int64_t pruned = 0;
  write([&](pg::Connection& db) {
    hold(db, id);
    if (last) {
      put_checkpoint(db, id, last->step, last->frames, last->body);
    } else {
      db.exec("DELETE FROM checkpoints WHERE job_id = $1", pg::Params().add(id));
    }
    db.exec(
        "UPDATE jobs SET state = $1, finished_at = $2, error = $3, summary = $4, owner = NULL, "
        "lease_until = NULL WHERE id = $5",
        pg::Params().add(to_string(state)).add(now).add(error).add(summary).add(id));
    notify(db, 's', to_string(state), id);
    if (keep > 0) pruned = prune_or_not(db, keep);
  });
  return pruned;
}

// The retention must not keep a job's end from being recorded: if it fails, it is undone alone.
std::int64_t PostgresStore::prune_or_not(pg::Connection& db, std::int64_t keep) {
  db.exec("SAVEPOINT retention");
  try {
    const std::int64_t pruned = delete_beyond(db, keep);
    db.exec("RELEASE retention");
    return pruned;
  } catch (const pg::Error& e) {
    if (e.transient()) throw;
    db.exec("ROLLBACK TO retention");
    db.exec("RELEASE retention");
    spdlog::warn("retention: {}", e.what());
    return 0;
  }
}

void PostgresStore::requeue(std::string_view id, const std::optional<JobCheckpoint>& at) {
  write([&](pg::Connection& db) {
    hold(db, id);
    if (at) put_checkpoint(db, id, at->step, at->frames, at->body);
    db.exec(
        "UPDATE jobs SET state = 'queued', started_at = NULL, owner = NULL, lease_until = NULL "
        "WHERE id = $1",
        pg::Params().add(id));
    notify(db, 's', "queued", id);
    notify(db, 'q', "-", "-");
  });
}

bool PostgresStore::remove(std::string_view id) {
  bool removed = false;
  write([&](pg::Connection& db) {
    removed =
        db.exec(sql("DELETE FROM jobs WHERE id = $1 AND ", kFinished).c_str(), pg::Params().add(id))
            .affected() > 0;
    if (removed) {
      db.exec("DELETE FROM frames WHERE job_id = $1", pg::Params().add(id));
      db.exec("DELETE FROM checkpoints WHERE job_id = $1", pg::Params().add(id));
    }
  });
  return removed;
}

std::int64_t PostgresStore::prune(std::int64_t keep) {
  std::int64_t pruned = 0;
  write([&](pg::Connection& db) { pruned = delete_beyond(db, keep); });
  return pruned;
}

std::int64_t PostgresStore::delete_beyond(pg::Connection& db, std::int64_t keep) {
  const std::string beyond = sql("(SELECT id FROM jobs WHERE batch IS NULL AND ", kFinished,
                                 " ORDER BY finished_at DESC, ord DESC OFFSET $1)");
  for (const char* table : {"frames", "checkpoints"}) {
    db.exec(sql("DELETE FROM ", table, " WHERE job_id IN " + beyond).c_str(),
            pg::Params().add(keep));
  }
  return db.exec(sql("DELETE FROM jobs WHERE id IN ", beyond).c_str(), pg::Params().add(keep))
      .affected();
}

}  // namespace grainstorm::server
