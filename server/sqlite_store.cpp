#include "sqlite_store.hpp"

#include <spdlog/spdlog.h>

#include <limits>
#include <utility>

#include "store_sql.hpp"

namespace grainstorm::server {
namespace {

using namespace store_sql;

// Version 1 added jobs.crashes, version 2 jobs.resumed_from_step and the checkpoints, version 3
// the batches; an older store gets what it lacks on open.
constexpr int kSchemaVersion = 3;

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS jobs (
  id TEXT PRIMARY KEY,
  ord INTEGER NOT NULL UNIQUE,
  priority INTEGER NOT NULL,
  state TEXT NOT NULL,
  name TEXT NOT NULL,
  scene TEXT NOT NULL,
  submitted_at REAL NOT NULL,
  started_at REAL,
  finished_at REAL,
  steps_done INTEGER NOT NULL DEFAULT 0,
  steps_total INTEGER NOT NULL,
  frames INTEGER NOT NULL DEFAULT 0,
  attempts INTEGER NOT NULL DEFAULT 0,
  error TEXT NOT NULL DEFAULT '',
  summary TEXT NOT NULL DEFAULT '',
  crashes INTEGER NOT NULL DEFAULT 0,
  resumed_from_step INTEGER,
  batch TEXT,
  batch_index INTEGER NOT NULL DEFAULT 0
);
CREATE INDEX IF NOT EXISTS jobs_by_state ON jobs (state, ord);
CREATE INDEX IF NOT EXISTS jobs_by_batch ON jobs (batch, batch_index) WHERE batch IS NOT NULL;
CREATE TABLE IF NOT EXISTS batches (
  id TEXT PRIMARY KEY,
  spec TEXT NOT NULL,
  submitted_at REAL NOT NULL
);
CREATE TABLE IF NOT EXISTS frames (
  job_id TEXT NOT NULL,
  seq INTEGER NOT NULL,
  body TEXT NOT NULL,
  PRIMARY KEY (job_id, seq)
) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS checkpoints (
  job_id TEXT PRIMARY KEY,
  step INTEGER NOT NULL,
  frames INTEGER NOT NULL,
  body BLOB NOT NULL
);
)sql";

// Readers kept open between reads; more are opened while more threads read at once.
constexpr std::size_t kIdleReaders = 8;

JobRecord read_record(const sqlite::Statement& row) {
  JobRecord job;
  job.id = row.text(0);
  job.order = row.int64(1);
  job.priority = static_cast<int>(row.int64(2));
  job.state = parse_state(row.text(3)).value_or(JobState::failed);
  job.name = row.text(4);
  job.submitted_at = row.real(5);
  job.started_at = row.optional_real(6);
  job.finished_at = row.optional_real(7);
  job.steps_done = row.int64(8);
  job.steps_total = row.int64(9);
  job.frames = row.int64(10);
  job.attempts = static_cast<int>(row.int64(11));
  job.error = row.text(12);
  job.resumed_from_step = row.optional_int64(13);
  job.scene = row.text(14);
  job.summary = row.text(15);
  job.batch = row.text(16);  // "" for NULL
  job.batch_index = row.int64(17);
  return job;
}

int user_version(const sqlite::Database& db) {
  sqlite::Statement st(db, "PRAGMA user_version");
  st.step();
  return static_cast<int>(st.int64(0));
}

std::optional<JobCheckpoint> read_checkpoint(const sqlite::Database& db, std::string_view id) {
  sqlite::Statement st(db, "SELECT step, frames, body FROM checkpoints WHERE job_id = ?");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return JobCheckpoint{st.int64(0), st.int64(1), st.blob(2)};
}

bool has_jobs_table(const sqlite::Database& db) {
  sqlite::Statement st(db, "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = 'jobs'");
  return st.step();
}

}  // namespace

// A read connection borrowed for one read and given back after it.
class SqliteStore::Reader {
 public:
  explicit Reader(const SqliteStore& store) : store_(store), db_(store.take_reader()) {}
  ~Reader() { store_.return_reader(std::move(db_)); }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  const sqlite::Database& db() const { return *db_; }

 private:
  const SqliteStore& store_;
  std::unique_ptr<sqlite::Database> db_;
};

SqliteStore::SqliteStore(const std::filesystem::path& dir, StoreOptions options)
    : file_(dir / "grainstorm.db"), db_(file_) {
  db_.exec("PRAGMA journal_mode=WAL");
  // NORMAL in WAL mode survives a killed process; only a power loss may drop the last commits.
  db_.exec("PRAGMA synchronous=NORMAL");
  watch_.set_check(run_check(options.check));
  migrate();
  if (options.max_bytes > 0) {
    sqlite::Statement size(db_, "PRAGMA page_size");
    size.step();
    const std::int64_t pages = std::max<std::int64_t>(1, options.max_bytes / size.int64(0));
    db_.exec(("PRAGMA max_page_count = " + std::to_string(pages)).c_str());
  }
}

// Checked before anything is written, so that what it finds was there before this daemon. Some
// damage stops the check itself: that is a finding too.
std::string SqliteStore::run_check(StoreOptions::Check check) {
  if (check == StoreOptions::Check::none) return "skipped";
  std::string findings;
  try {
    sqlite::Statement st(db_, check == StoreOptions::Check::quick ? "PRAGMA quick_check(20)"
                                                                  : "PRAGMA integrity_check(20)");
    while (st.step()) findings += (findings.empty() ? "" : "; ") + st.text(0);
  } catch (const sqlite::Error& e) {
    findings += (findings.empty() ? "" : "; ") + std::string(e.what());
  }
  if (findings != "ok") {
    spdlog::error("the store {} is damaged: {}; reads of the damaged pages fail (-32603)",
                  file_.string(), findings);
  }
  return findings;
}

void SqliteStore::migrate() {
  if (user_version(db_) >= kSchemaVersion) return;
  sqlite::Transaction tx(db_);
  const int version = user_version(db_);
  if (has_jobs_table(db_) && version < 1) {
    db_.exec("ALTER TABLE jobs ADD COLUMN crashes INTEGER NOT NULL DEFAULT 0");
  }
  if (has_jobs_table(db_) && version < 2) {
    db_.exec("ALTER TABLE jobs ADD COLUMN resumed_from_step INTEGER");
  }
  if (has_jobs_table(db_) && version < 3) {
    db_.exec("ALTER TABLE jobs ADD COLUMN batch TEXT");
    db_.exec("ALTER TABLE jobs ADD COLUMN batch_index INTEGER NOT NULL DEFAULT 0");
  }
  db_.exec(kSchema);
  db_.exec(("PRAGMA user_version = " + std::to_string(kSchemaVersion)).c_str());
  tx.commit();
}

std::unique_ptr<sqlite::Database> SqliteStore::take_reader() const {
  {
    std::lock_guard lock(readers_mutex_);
    if (!idle_readers_.empty()) {
      auto db = std::move(idle_readers_.back());
      idle_readers_.pop_back();
      return db;
    }
  }
  return std::make_unique<sqlite::Database>(file_, sqlite::Database::Access::read_only);
}

void SqliteStore::return_reader(std::unique_ptr<sqlite::Database> db) const {
  std::lock_guard lock(readers_mutex_);
  if (idle_readers_.size() < kIdleReaders) idle_readers_.push_back(std::move(db));
}

void SqliteStore::write(const std::function<void()>& body) {
  std::lock_guard lock(write_mutex_);
  try {
    body();
  } catch (const sqlite::Error& e) {
    if (e.code() != SQLITE_FULL && e.code() != SQLITE_BUSY) throw;
    throw watch_.refused(e.what());
  }
  watch_.committed();
}

std::int64_t SqliteStore::insert(const JobRecord& job) {
  std::int64_t order = 0;
  write([&] { order = insert_job(job); });
  return order;
}

// Inside a write: the next submission order, and a batch column NULL for a job of no batch.
std::int64_t SqliteStore::insert_job(const JobRecord& job) {
  sqlite::Statement st(db_,
                       "INSERT INTO jobs (id, ord, priority, state, name, scene, submitted_at, "
                       "steps_total, batch, batch_index) VALUES (?, (SELECT COALESCE(MAX(ord), 0) "
                       "+ 1 FROM jobs), ?, ?, ?, ?, ?, ?, NULLIF(?, ''), ?) RETURNING ord");
  st.bind(1, job.id).bind(2, job.priority).bind(3, to_string(job.state));
  st.bind(4, job.name).bind(5, job.scene).bind(6, job.submitted_at).bind(7, job.steps_total);
  st.bind(8, job.batch).bind(9, job.batch_index);
  st.step();
  return st.int64(0);
}

std::vector<std::int64_t> SqliteStore::insert_batch(std::string_view id, std::string_view spec,
                                                    double now,
                                                    const std::vector<JobRecord>& jobs) {
  std::vector<std::int64_t> orders;
  write([&] {
    sqlite::Transaction tx(db_);
    sqlite::Statement(db_, "INSERT INTO batches (id, spec, submitted_at) VALUES (?, ?, ?)")
        .bind(1, id)
        .bind(2, spec)
        .bind(3, now)
        .run();
    for (const JobRecord& job : jobs) orders.push_back(insert_job(job));
    tx.commit();
  });
  return orders;
}

std::optional<std::string> SqliteStore::batch(std::string_view id) const {
  const Reader reader(*this);
  sqlite::Statement st(reader.db(), "SELECT spec FROM batches WHERE id = ?");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return st.text(0);
}

std::vector<JobRecord> SqliteStore::batch_jobs(std::string_view id) const {
  const Reader reader(*this);
  sqlite::Statement st(reader.db(),
                       (std::string(kRuns) + "WHERE batch = ? ORDER BY batch_index").c_str());
  st.bind(1, id);
  std::vector<JobRecord> jobs;
  while (st.step()) jobs.push_back(read_record(st));
  return jobs;
}

std::optional<JobRecord> SqliteStore::find(std::string_view id) const {
  const Reader reader(*this);
  sqlite::Statement st(reader.db(), (std::string(kAll) + "WHERE id = ?").c_str());
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return read_record(st);
}

std::optional<JobRecord> SqliteStore::status(std::string_view id) const {
  const Reader reader(*this);
  sqlite::Statement st(reader.db(), (std::string(kLight) + "WHERE id = ?").c_str());
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return read_record(st);
}

JobStore::Page SqliteStore::list(std::optional<JobState> state, std::int64_t limit,
                                 std::optional<std::int64_t> before) const {
  const Reader reader(*this);
  const std::string where = state ? "WHERE state = ?1 " : "WHERE ?1 IS NULL ";
  sqlite::Statement st(reader.db(),
                       (kLight + where + "AND ord < ?2 ORDER BY ord DESC LIMIT ?3").c_str());
  if (state) st.bind(1, to_string(*state));
  st.bind(2, before.value_or(std::numeric_limits<std::int64_t>::max())).bind(3, limit + 1);
  Page page;
  while (st.step()) page.jobs.push_back(read_record(st));
  if (static_cast<std::int64_t>(page.jobs.size()) > limit) {
    page.jobs.pop_back();
    page.next = page.jobs.back().order;
  }
  return page;
}

std::int64_t SqliteStore::count(JobState state) const {
  const Reader reader(*this);
  sqlite::Statement st(reader.db(), "SELECT COUNT(*) FROM jobs WHERE state = ?");
  st.bind(1, to_string(state));
  st.step();
  return st.int64(0);
}

std::optional<JobCheckpoint> SqliteStore::start(std::string_view id, double now) {
  std::optional<JobCheckpoint> checkpoint;
  write([&] {
    sqlite::Transaction tx(db_);
    checkpoint = read_checkpoint(db_, id);
    const std::int64_t frames = checkpoint ? checkpoint->frames : 0;
    const std::int64_t step = checkpoint ? checkpoint->step : 0;
    sqlite::Statement(db_, "DELETE FROM frames WHERE job_id = ? AND seq >= ?")
        .bind(1, id)
        .bind(2, frames)
        .run();
    sqlite::Statement st(db_,
                         "UPDATE jobs SET state = 'running', started_at = ?, steps_done = ?, "
                         "frames = ?, attempts = attempts + 1, resumed_from_step = ? WHERE id = ?");
    const std::optional<std::int64_t> resumed_from =
        checkpoint ? std::optional(step) : std::nullopt;
    st.bind(1, now).bind(2, step).bind(3, frames).bind(4, resumed_from).bind(5, id).run();
    tx.commit();
  });
  return checkpoint;
}

void SqliteStore::save_checkpoint(std::string_view id, std::int64_t step, std::int64_t frames,
                                  std::string_view body) {
  write([&] { put_checkpoint(id, step, frames, body); });
}

void SqliteStore::put_checkpoint(std::string_view id, std::int64_t step, std::int64_t frames,
                                 std::string_view body) {
  sqlite::Statement(db_,
                    "INSERT OR REPLACE INTO checkpoints (job_id, step, frames, body) "
                    "VALUES (?, ?, ?, ?)")
      .bind(1, id)
      .bind(2, step)
      .bind(3, frames)
      .bind_blob(4, body)
      .run();
}

std::optional<JobCheckpoint> SqliteStore::checkpoint(std::string_view id) const {
  const Reader reader(*this);
  return read_checkpoint(reader.db(), id);
}

bool SqliteStore::extend(std::string_view id, std::string_view scene, std::int64_t steps_total) {
  bool extended = false;
  write([&] {
    sqlite::Statement st(db_,
                         "UPDATE jobs SET state = 'queued', scene = ?, steps_total = ?, "
                         "started_at = NULL, finished_at = NULL, summary = '', error = '' "
                         "WHERE id = ? AND state = 'succeeded' AND "
                         "EXISTS (SELECT 1 FROM checkpoints WHERE job_id = jobs.id)");
    st.bind(1, scene).bind(2, steps_total).bind(3, id).run();
    extended = sqlite3_changes(db_.handle()) > 0;
  });
  return extended;
}

void SqliteStore::add_frame(std::string_view id, std::int64_t seq, std::int64_t step,
                            std::string_view json) {
  write([&] {
    sqlite::Transaction tx(db_);
    sqlite::Statement(db_, "INSERT OR REPLACE INTO frames (job_id, seq, body) VALUES (?, ?, ?)")
        .bind(1, id)
        .bind(2, seq)
        .bind(3, json)
        .run();
    sqlite::Statement(db_, "UPDATE jobs SET steps_done = ?, frames = ? WHERE id = ?")
        .bind(1, step)
        .bind(2, seq + 1)
        .bind(3, id)
        .run();
    tx.commit();
  });
}

std::int64_t SqliteStore::finish(std::string_view id, JobState state, double now,
                                 std::string_view error, std::string_view summary,
                                 std::int64_t keep, const std::optional<JobCheckpoint>& last) {
  std::int64_t pruned = 0;
  write([&] {
    sqlite::Transaction tx(db_);
    if (last) {
      put_checkpoint(id, last->step, last->frames, last->body);
    } else {
      sqlite::Statement(db_, "DELETE FROM checkpoints WHERE job_id = ?").bind(1, id).run();
    }
    sqlite::Statement st(db_,
                         "UPDATE jobs SET state = ?, finished_at = ?, error = ?, summary = ? "
                         "WHERE id = ?");
    st.bind(1, to_string(state)).bind(2, now).bind(3, error).bind(4, summary).bind(5, id).run();
    if (keep > 0) pruned = prune_or_not(keep);
    tx.commit();
  });
  return pruned;
}

// The retention must not keep a job's end from being recorded: if it fails (a damaged page of an
// old job), it is undone alone.
std::int64_t SqliteStore::prune_or_not(std::int64_t keep) {
  db_.exec("SAVEPOINT retention");
  try {
    const std::int64_t pruned = delete_beyond(keep);
    db_.exec("RELEASE retention");
    return pruned;
  } catch (const sqlite::Error& e) {
    db_.exec("ROLLBACK TO retention");
    db_.exec("RELEASE retention");
    spdlog::warn("retention: {}", e.what());
    return 0;
  }
}

void SqliteStore::requeue(std::string_view id, const std::optional<JobCheckpoint>& at) {
  write([&] {
    sqlite::Transaction tx(db_);
    if (at) put_checkpoint(id, at->step, at->frames, at->body);
    sqlite::Statement(db_, "UPDATE jobs SET state = 'queued', started_at = NULL WHERE id = ?")
        .bind(1, id)
        .run();
    tx.commit();
  });
}

bool SqliteStore::remove(std::string_view id) {
  bool removed = false;
  write([&] {
    sqlite::Transaction tx(db_);
    sqlite::Statement(db_, (std::string("DELETE FROM jobs WHERE id = ? AND ") + kFinished).c_str())
        .bind(1, id)
        .run();
    removed = sqlite3_changes(db_.handle()) > 0;
    if (removed) {
      sqlite::Statement(db_, "DELETE FROM frames WHERE job_id = ?").bind(1, id).run();
      sqlite::Statement(db_, "DELETE FROM checkpoints WHERE job_id = ?").bind(1, id).run();
    }
    tx.commit();
  });
  return removed;
}

std::int64_t SqliteStore::prune(std::int64_t keep) {
  std::int64_t pruned = 0;
  write([&] {
    sqlite::Transaction tx(db_);
    pruned = delete_beyond(keep);
    tx.commit();
  });
  return pruned;
}

std::int64_t SqliteStore::delete_beyond(std::int64_t keep) {
  const std::string beyond = std::string("(SELECT id FROM jobs WHERE batch IS NULL AND ") +
                             kFinished + " ORDER BY finished_at DESC, ord DESC LIMIT -1 OFFSET ?)";
  for (const char* table : {"frames", "checkpoints"}) {
    sqlite::Statement(db_,
                      ("DELETE FROM " + std::string(table) + " WHERE job_id IN " + beyond).c_str())
        .bind(1, keep)
        .run();
  }
  sqlite::Statement(db_, ("DELETE FROM jobs WHERE id IN " + beyond).c_str()).bind(1, keep).run();
  return sqlite3_changes(db_.handle());
}

std::vector<std::string> SqliteStore::recover(int max_crashes, double now) {
  std::vector<std::string> failed;
  write([&] {
    sqlite::Transaction tx(db_);
    // A crash after a new checkpoint counts alone: the job got further, so it is not what kills
    // the daemon every time.
    db_.exec(
        "UPDATE jobs SET crashes = CASE WHEN COALESCE((SELECT step FROM checkpoints WHERE job_id "
        "= jobs.id), 0) > COALESCE(resumed_from_step, 0) THEN 1 ELSE crashes + 1 END "
        "WHERE state = 'running'");
    sqlite::Statement doomed(db_, "SELECT id FROM jobs WHERE state = 'running' AND crashes >= ?");
    doomed.bind(1, max_crashes);
    while (doomed.step()) failed.push_back(doomed.text(0));
    const std::string why = "grainstormd stopped without a shutdown " +
                            std::to_string(max_crashes) +
                            " time(s) while running this job (the job may be what kills it); it "
                            "is not run again";
    sqlite::Statement(db_,
                      "UPDATE jobs SET state = 'failed', finished_at = ?, error = ? "
                      "WHERE state = 'running' AND crashes >= ?")
        .bind(1, now)
        .bind(2, why)
        .bind(3, max_crashes)
        .run();
    db_.exec("UPDATE jobs SET state = 'queued', started_at = NULL WHERE state = 'running'");
    tx.commit();
  });
  return failed;
}

std::vector<JobRecord> SqliteStore::unfinished() const {
  const Reader reader(*this);
  sqlite::Statement st(
      reader.db(),
      (std::string(kLight) + "WHERE state IN ('queued', 'running') ORDER BY ord").c_str());
  std::vector<JobRecord> jobs;
  while (st.step()) jobs.push_back(read_record(st));
  return jobs;
}

std::vector<StoredFrame> SqliteStore::frames(std::string_view id, std::int64_t from_seq,
                                             std::int64_t max_count, std::size_t max_bytes) const {
  const Reader reader(*this);
  sqlite::Statement st(reader.db(),
                       "SELECT seq, body FROM frames WHERE job_id = ? AND seq >= ? ORDER BY seq "
                       "LIMIT ?");
  st.bind(1, id).bind(2, from_seq).bind(3, max_count);
  std::vector<StoredFrame> frames;
  std::size_t bytes = 0;
  while (st.step()) {
    StoredFrame frame{st.int64(0), st.text(1)};
    bytes += frame.json.size();
    if (!frames.empty() && bytes > max_bytes) break;
    frames.push_back(std::move(frame));
  }
  return frames;
}

}  // namespace grainstorm::server
