#include "store_probe.hpp"

#include <libpq-fe.h>

#include <fstream>
#include <memory>
#include <stdexcept>

#include "daemon.hpp"

namespace grainstorm::server_test {
namespace {

sqlite3* open(const std::filesystem::path& db) {
  sqlite3* handle = nullptr;
  if (sqlite3_open_v2(db.c_str(), &handle, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
    sqlite3_close(handle);
    throw std::runtime_error("cannot open " + db.string());
  }
  sqlite3_busy_timeout(handle, 10000);
  return handle;
}

}  // namespace

std::string integrity_check(const std::filesystem::path& db) {
  sqlite3* handle = open(db);
  sqlite3_stmt* st = nullptr;
  std::string findings;
  if (sqlite3_prepare_v2(handle, "PRAGMA integrity_check", -1, &st, nullptr) == SQLITE_OK) {
    while (sqlite3_step(st) == SQLITE_ROW) {
      if (!findings.empty()) findings += "; ";
      findings += reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
    }
  } else {
    findings = sqlite3_errmsg(handle);
  }
  sqlite3_finalize(st);
  sqlite3_close(handle);
  return findings;
}

StoreLock::StoreLock(const std::filesystem::path& db) : db_(open(db)) {
  if (sqlite3_exec(db_, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr) != SQLITE_OK) {
    sqlite3_close(db_);
    throw std::runtime_error("cannot lock " + db.string());
  }
}

StoreLock::~StoreLock() {
  sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  sqlite3_close(db_);
}

std::vector<int> leaf_pages(const std::filesystem::path& db, const std::string& table) {
  sqlite3* handle = open(db);
  sqlite3_stmt* st = nullptr;
  std::vector<int> pages;
  const char* sql =
      "SELECT pageno FROM dbstat WHERE name = ? AND pagetype = 'leaf' ORDER BY pageno";
  if (sqlite3_prepare_v2(handle, sql, -1, &st, nullptr) == SQLITE_OK) {
    sqlite3_bind_text(st, 1, table.c_str(), -1, SQLITE_TRANSIENT);
    while (sqlite3_step(st) == SQLITE_ROW) pages.push_back(sqlite3_column_int(st, 0));
  }
  sqlite3_finalize(st);
  sqlite3_close(handle);
  return pages;
}

void damage_page(const std::filesystem::path& db, int page) {
  std::fstream file(db, std::ios::in | std::ios::out | std::ios::binary);
  file.seekp(static_cast<std::streamoff>(page - 1) * 4096);
  const std::string garbage(4096, '\xa5');
  file.write(garbage.data(), static_cast<std::streamsize>(garbage.size()));
}

namespace {

using Connection = std::unique_ptr<PGconn, void (*)(PGconn*)>;
using Result = std::unique_ptr<PGresult, void (*)(PGresult*)>;

Connection connect_pg(const std::string& uri) {
  Connection db(PQconnectdb(uri.c_str()), PQfinish);
  if (PQstatus(db.get()) != CONNECTION_OK) {
    throw std::runtime_error(std::string("cannot connect: ") + PQerrorMessage(db.get()));
  }
  return db;
}

Result query(PGconn* db, const char* sql, const std::vector<std::string>& params, int binary = 0) {
  std::vector<const char*> values;
  std::vector<int> lengths, formats;
  for (std::size_t i = 0; i < params.size(); ++i) {
    values.push_back(params[i].data());
    lengths.push_back(static_cast<int>(params[i].size()));
    formats.push_back(i == 0 ? binary : 0);  // only a first parameter may be binary
  }
  Result r(PQexecParams(db, sql, static_cast<int>(params.size()), nullptr, values.data(),
                        lengths.data(), formats.data(), binary),
           PQclear);
  const auto status = PQresultStatus(r.get());
  if (status != PGRES_TUPLES_OK && status != PGRES_COMMAND_OK) {
    throw std::runtime_error(std::string("query failed: ") + PQerrorMessage(db));
  }
  return r;
}

}  // namespace

std::string postgres_check(const std::string& uri) {
  const Connection db = connect_pg(uri);
  const std::pair<const char*, const char*> checks[] = {
      {"frames of no job",
       "SELECT count(*) FROM frames f WHERE NOT EXISTS (SELECT 1 FROM jobs j WHERE j.id = "
       "f.job_id)"},
      {"succeeded jobs whose frame count is not their stored frames",
       "SELECT count(*) FROM jobs j WHERE state = 'succeeded' AND frames <> (SELECT count(*) "
       "FROM frames f WHERE f.job_id = j.id)"},
      {"running jobs no daemon holds",
       "SELECT count(*) FROM jobs WHERE state = 'running' AND owner IS NULL"},
  };
  std::string findings;
  for (const auto& [what, sql] : checks) {
    const Result r = query(db.get(), sql, {});
    const std::string n = PQgetvalue(r.get(), 0, 0);
    if (n != "0") findings += (findings.empty() ? "" : "; ") + n + " " + what;
  }
  return findings.empty() ? "ok" : findings;
}

std::string read_checkpoint(const std::filesystem::path& data, const std::string& id) {
  if (postgres_host()) {
    const Connection db = connect_pg(store_uri(data));
    const Result r = query(db.get(), "SELECT body FROM checkpoints WHERE job_id = $1", {id}, 1);
    if (PQntuples(r.get()) == 0) return {};
    return {PQgetvalue(r.get(), 0, 0), static_cast<std::size_t>(PQgetlength(r.get(), 0, 0))};
  }
  sqlite3* handle = open(data / "grainstorm.db");
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(handle, "SELECT body FROM checkpoints WHERE job_id = ?", -1, &st, nullptr);
  sqlite3_bind_text(st, 1, id.c_str(), -1, SQLITE_TRANSIENT);
  std::string body;
  if (sqlite3_step(st) == SQLITE_ROW) {
    body.assign(static_cast<const char*>(sqlite3_column_blob(st, 0)),
                static_cast<std::size_t>(sqlite3_column_bytes(st, 0)));
  }
  sqlite3_finalize(st);
  sqlite3_close(handle);
  return body;
}

void replace_checkpoint(const std::filesystem::path& data, const std::string& id,
                        const std::string& body) {
  if (postgres_host()) {
    const Connection db = connect_pg(store_uri(data));
    const Result r =
        query(db.get(), "UPDATE checkpoints SET body = $1 WHERE job_id = $2", {body, id}, 1);
    if (std::string(PQcmdTuples(r.get())) != "1")
      throw std::runtime_error("no checkpoint of " + id);
    return;
  }
  sqlite3* handle = open(data / "grainstorm.db");
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(handle, "UPDATE checkpoints SET body = ? WHERE job_id = ?", -1, &st, nullptr);
  sqlite3_bind_blob(st, 1, body.data(), static_cast<int>(body.size()), SQLITE_TRANSIENT);
  sqlite3_bind_text(st, 2, id.c_str(), -1, SQLITE_TRANSIENT);
  const bool done = sqlite3_step(st) == SQLITE_DONE && sqlite3_changes(handle) == 1;
  sqlite3_finalize(st);
  sqlite3_close(handle);
  if (!done) throw std::runtime_error("no checkpoint of " + id);
}

}  // namespace grainstorm::server_test
