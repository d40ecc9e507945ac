// The test's own look into a daemon's store file, through SQLite beside the daemon (WAL lets it).
#pragma once

#include <sqlite3.h>

#include <filesystem>
#include <string>
#include <vector>

namespace grainstorm::server_test {

// PRAGMA integrity_check's findings: "ok" for a sound store.
std::string integrity_check(const std::filesystem::path& db);

// Holds the store's write lock (BEGIN IMMEDIATE) while it lives, as a backup tool or another
// process might: the daemon's writes then fail with SQLITE_BUSY after its busy timeout.
class StoreLock {
 public:
  explicit StoreLock(const std::filesystem::path& db);
  ~StoreLock();
  StoreLock(const StoreLock&) = delete;
  StoreLock& operator=(const StoreLock&) = delete;

 private:
  sqlite3* db_ = nullptr;
};

// The leaf pages of a table's b-tree, numbered from 1 as SQLite numbers them (its dbstat table).
std::vector<int> leaf_pages(const std::filesystem::path& db, const std::string& table);

// What a PostgreSQL store holds that it should not: frames of no job, succeeded jobs whose frame
// count is not their stored frames, running jobs no daemon holds. "ok" when there is none.
std::string postgres_check(const std::string& uri);

// A job's checkpoint body, read from and written to the store of the --data directory `data`
// (SQLite or, for the PostgreSQL tests, its database).
std::string read_checkpoint(const std::filesystem::path& data, const std::string& id);
void replace_checkpoint(const std::filesystem::path& data, const std::string& id,
                        const std::string& body);

// Overwrites one 4096-byte page (numbered from 1) of a store file with garbage.
void damage_page(const std::filesystem::path& db, int page);

}  // namespace grainstorm::server_test
