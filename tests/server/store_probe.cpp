#include "store_probe.hpp"

#include <fstream>
#include <stdexcept>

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

}  // namespace grainstorm::server_test
