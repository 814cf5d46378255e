// The RunStore contract fixture: a backend under test, SQLite (a temp directory) or PostgreSQL
// (a real server: SRBLAB_TEST_POSTGRES, set by tests/deploy/with_postgres.sh; each test gets a
// schema of its own), plus a run maker and a psql-like helper. Used by
// run_store_contract_test.cc and run_store_retention_test.cc.
#pragma once

#include <gtest/gtest.h>
#include <libpq-fe.h>
#include <sqlite3.h>

#include <cstdlib>
#include <memory>
#include <random>
#include <string>

#include "srblab/store/run_store.h"
#include "temp_dir.h"

namespace srblab::server::testing {

using nlohmann::json;

inline constexpr const char* kPostgresEnv = "SRBLAB_TEST_POSTGRES";
inline constexpr const char* kNoPostgres =
    "SRBLAB_TEST_POSTGRES is not set: the PostgreSQL cases run through "
    "tests/deploy/with_postgres.sh (ctest -R RunStoreContract.PostgreSQL)";

inline RunRecord MakeRun(const std::string& id, RunStatus status, int64_t created_ms = 0) {
  RunRecord run;
  run.id = id;
  run.route = "force-profile";
  run.status = status;
  run.request = {{"speed_rpm", 750}, {"note", "µm ± π"}};
  run.created_ms = created_ms;
  if (status == RunStatus::kDone) {
    run.progress = 1;
    run.result = {{"bpfo_hz", 115.95}, {"force", {{"y_N", {1.5, -2.25, 3e-9}}}}};
  }
  return run;
}

// psql-like helper on a connection of the test's own (not the store's pool).
class Sql {
 public:
  explicit Sql(const std::string& conninfo) : conn_(PQconnectdb(conninfo.c_str())) {
    if (PQstatus(conn_) != CONNECTION_OK) {
      throw std::runtime_error(std::string("test: cannot connect: ") + PQerrorMessage(conn_));
    }
    PQsetNoticeProcessor(
        conn_, [](void*, const char*) {}, nullptr);
  }
  ~Sql() { PQfinish(conn_); }
  Sql(const Sql&) = delete;
  Sql& operator=(const Sql&) = delete;

  // Runs `sql`; returns the first column of the first row ("" if none).
  std::string Exec(const std::string& sql) {
    PGresult* r = PQexec(conn_, sql.c_str());
    const ExecStatusType status = PQresultStatus(r);
    std::string value;
    if (status == PGRES_TUPLES_OK && PQntuples(r) > 0) value = PQgetvalue(r, 0, 0);
    const std::string why = PQresultErrorMessage(r);
    PQclear(r);
    if (status != PGRES_COMMAND_OK && status != PGRES_TUPLES_OK) {
      throw std::runtime_error("test SQL failed: " + sql + ": " + why);
    }
    return value;
  }

 private:
  PGconn* conn_;
};

inline std::string RandomSuffix() {
  std::random_device device;
  return std::to_string(device()) + std::to_string(device() % 1000);
}

// A backend under test: Open() gives a store on this test's data, the same data every time, so
// that destroying a store and opening another is a restart.
class RunStoreContract : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (GetParam() == "PostgreSQL") {
      const char* base = std::getenv(kPostgresEnv);
      if (!base || !*base) GTEST_SKIP() << kNoPostgres;
      schema_ = "contract_" + RandomSuffix();
      sql_ = std::make_unique<Sql>(base);
      sql_->Exec("CREATE SCHEMA " + schema_);
      sql_->Exec("SET search_path TO " + schema_);
      const std::string url = base;
      conninfo_ = url + (url.find('?') == std::string::npos ? "?" : "&") +
                  "options=-csearch_path%3D" + schema_;
    }
  }
  void TearDown() override {
    if (sql_) sql_->Exec("DROP SCHEMA " + schema_ + " CASCADE");
  }

  std::unique_ptr<RunStore> Open(const PostgresStoreOptions& options = {}) {
    if (GetParam() == "SQLite") return OpenSqliteRunStore(dir_.path());
    return OpenPostgresRunStore(conninfo_, options);
  }

  // Makes the stored schema look written by a newer srblab.
  void WriteNewerSchemaVersion() {
    if (GetParam() == "SQLite") {
      sqlite3* db = nullptr;
      ASSERT_EQ(sqlite3_open((dir_.path() / "srblab.db").c_str(), &db), SQLITE_OK);
      sqlite3_exec(db, "INSERT INTO schema_version VALUES (99)", nullptr, nullptr, nullptr);
      sqlite3_close(db);
    } else {
      sql_->Exec("INSERT INTO schema_migrations VALUES (99, 'from the future', 0)");
    }
  }

  TempDir dir_;
  std::string schema_;
  std::string conninfo_;
  std::unique_ptr<Sql> sql_;
};

}  // namespace srblab::server::testing
