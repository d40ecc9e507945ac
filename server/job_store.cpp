#include "job_store.hpp"

namespace grainstorm::server {
namespace {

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
  summary TEXT NOT NULL DEFAULT ''
);
CREATE INDEX IF NOT EXISTS jobs_by_state ON jobs (state, ord);
CREATE TABLE IF NOT EXISTS frames (
  job_id TEXT NOT NULL,
  seq INTEGER NOT NULL,
  body TEXT NOT NULL,
  PRIMARY KEY (job_id, seq)
) WITHOUT ROWID;
)sql";

// Column lists: the full record, and the listing one (scene and summary left out).
constexpr const char* kAll =
    "SELECT id, ord, priority, state, name, submitted_at, started_at, finished_at, steps_done, "
    "steps_total, frames, attempts, error, scene, summary FROM jobs ";
constexpr const char* kLight =
    "SELECT id, ord, priority, state, name, submitted_at, started_at, finished_at, steps_done, "
    "steps_total, frames, attempts, error, '', '' FROM jobs ";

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
  job.scene = row.text(13);
  job.summary = row.text(14);
  return job;
}

}  // namespace

JobStore::JobStore(const std::filesystem::path& dir) : db_(dir / "grainstorm.db") {
  db_.exec("PRAGMA journal_mode=WAL");
  // NORMAL in WAL mode survives a killed process; only a power loss may drop the last commits.
  db_.exec("PRAGMA synchronous=NORMAL");
  db_.exec(kSchema);
}

void JobStore::insert(const JobRecord& job) {
  std::lock_guard lock(mutex_);
  sqlite::Statement st(db_,
                       "INSERT INTO jobs (id, ord, priority, state, name, scene, submitted_at, "
                       "steps_total) VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
  st.bind(1, job.id).bind(2, job.order).bind(3, job.priority).bind(4, to_string(job.state));
  st.bind(5, job.name).bind(6, job.scene).bind(7, job.submitted_at).bind(8, job.steps_total);
  st.run();
}

std::optional<JobRecord> JobStore::find(std::string_view id) const {
  std::lock_guard lock(mutex_);
  sqlite::Statement st(db_, (std::string(kAll) + "WHERE id = ?").c_str());
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return read_record(st);
}

std::vector<JobRecord> JobStore::list(std::optional<JobState> state, std::int64_t limit) const {
  std::lock_guard lock(mutex_);
  const std::string where = state ? "WHERE state = ? " : "WHERE ?1 IS NULL ";
  sqlite::Statement st(db_, (kLight + where + "ORDER BY ord DESC LIMIT ?2").c_str());
  if (state) st.bind(1, to_string(*state));
  st.bind(2, limit);
  std::vector<JobRecord> jobs;
  while (st.step()) jobs.push_back(read_record(st));
  return jobs;
}

std::int64_t JobStore::next_order() const {
  std::lock_guard lock(mutex_);
  sqlite::Statement st(db_, "SELECT COALESCE(MAX(ord), 0) + 1 FROM jobs");
  st.step();
  return st.int64(0);
}

void JobStore::start(std::string_view id, double now) {
  std::lock_guard lock(mutex_);
  sqlite::Transaction tx(db_);
  sqlite::Statement(db_, "DELETE FROM frames WHERE job_id = ?").bind(1, id).run();
  sqlite::Statement st(db_,
                       "UPDATE jobs SET state = 'running', started_at = ?, steps_done = 0, "
                       "frames = 0, attempts = attempts + 1 WHERE id = ?");
  st.bind(1, now).bind(2, id).run();
  tx.commit();
}

void JobStore::add_frame(std::string_view id, std::int64_t seq, std::int64_t step,
                         std::string_view json) {
  std::lock_guard lock(mutex_);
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
}

void JobStore::finish(std::string_view id, JobState state, double now, std::string_view error,
                      std::string_view summary) {
  std::lock_guard lock(mutex_);
  sqlite::Statement st(db_,
                       "UPDATE jobs SET state = ?, finished_at = ?, error = ?, summary = ? "
                       "WHERE id = ?");
  st.bind(1, to_string(state)).bind(2, now).bind(3, error).bind(4, summary).bind(5, id).run();
}

void JobStore::requeue(std::string_view id) {
  std::lock_guard lock(mutex_);
  sqlite::Statement(db_, "UPDATE jobs SET state = 'queued', started_at = NULL WHERE id = ?")
      .bind(1, id)
      .run();
}

std::vector<JobRecord> JobStore::recover() {
  std::lock_guard lock(mutex_);
  db_.exec("UPDATE jobs SET state = 'queued', started_at = NULL WHERE state = 'running'");
  sqlite::Statement st(db_, (std::string(kLight) + "WHERE state = 'queued' ORDER BY ord").c_str());
  std::vector<JobRecord> jobs;
  while (st.step()) jobs.push_back(read_record(st));
  return jobs;
}

std::vector<StoredFrame> JobStore::frames(std::string_view id, std::int64_t from_seq,
                                          std::int64_t max_count) const {
  std::lock_guard lock(mutex_);
  sqlite::Statement st(db_,
                       "SELECT seq, body FROM frames WHERE job_id = ? AND seq >= ? ORDER BY seq "
                       "LIMIT ?");
  st.bind(1, id).bind(2, from_seq).bind(3, max_count);
  std::vector<StoredFrame> frames;
  while (st.step()) frames.push_back({st.int64(0), st.text(1)});
  return frames;
}

}  // namespace grainstorm::server
