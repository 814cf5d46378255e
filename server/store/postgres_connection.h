// libpq plumbing of the PostgreSQL run store (postgres_run_store.cc): statement parameters,
// binary-format results, a small connection pool that retries a statement once on a dropped
// connection, and the connection string as a message can show it (never the password).
#pragma once

#include <libpq-fe.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "srblab/store/run_store.h"

namespace srblab::server::postgres {

inline constexpr const char* kConnectTimeoutSeconds = "10";

// One statement parameter: text (numbers as decimal text), binary bytes (bytea), or NULL.
struct Param {
  std::string value;
  bool is_null = false;
  bool binary = false;
};
inline Param Text(std::string text) { return {std::move(text), false, false}; }
inline Param Int(int64_t v) { return Text(std::to_string(v)); }
inline Param Double(double v) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;  // shortest exact round trip
  return Text(std::string(buf, end));
}
inline Param Bytes(const std::vector<uint8_t>& bytes) {
  return {std::string(bytes.begin(), bytes.end()), false, true};
}
inline Param Null() { return {std::string(), true, false}; }

inline std::string TrimMessage(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

// A query result in binary format (bigint and double as 8 big-endian bytes), cleared on exit.
class Result {
 public:
  explicit Result(PGresult* r) : r_(r) {}
  ~Result() { PQclear(r_); }
  Result(Result&& other) noexcept : r_(std::exchange(other.r_, nullptr)) {}
  Result(const Result&) = delete;
  Result& operator=(const Result&) = delete;
  Result& operator=(Result&&) = delete;

  int Rows() const { return PQntuples(r_); }
  int64_t Affected() const { return std::atoll(PQcmdTuples(r_)); }
  bool IsNull(int row, int col) const { return PQgetisnull(r_, row, col) != 0; }
  std::string Text(int row, int col) const {
    return std::string(PQgetvalue(r_, row, col), static_cast<size_t>(PQgetlength(r_, row, col)));
  }
  std::vector<uint8_t> Bytes(int row, int col) const {
    const auto* p = reinterpret_cast<const uint8_t*>(PQgetvalue(r_, row, col));
    return std::vector<uint8_t>(p, p + PQgetlength(r_, row, col));
  }
  int64_t Int(int row, int col) const { return static_cast<int64_t>(BigEndian(row, col)); }
  bool Bool(int row, int col) const {  // binary boolean: one byte
    return PQgetlength(r_, row, col) == 1 && PQgetvalue(r_, row, col)[0] != 0;
  }
  double Double(int row, int col) const { return std::bit_cast<double>(BigEndian(row, col)); }

 private:
  uint64_t BigEndian(int row, int col) const {
    if (PQgetlength(r_, row, col) != 8) {
      throw StoreError("run store: column " + std::to_string(col) + " is not 8 bytes wide");
    }
    const auto* p = reinterpret_cast<const uint8_t*>(PQgetvalue(r_, row, col));
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
    return v;
  }
  PGresult* r_;
};

// Up to `size` connections, opened when needed; Acquire blocks while all are busy.
class ConnectionPool {
 public:
  ConnectionPool(std::string conninfo, std::string where, int size)
      : conninfo_(std::move(conninfo)), where_(std::move(where)), size_(std::max(1, size)) {}
  ~ConnectionPool() {
    for (PGconn* c : idle_) PQfinish(c);
  }
  ConnectionPool(const ConnectionPool&) = delete;
  ConnectionPool& operator=(const ConnectionPool&) = delete;

  const std::string& where() const { return where_; }

  PGconn* Acquire() {
    {
      std::unique_lock lock(mutex_);
      available_.wait(lock, [&] { return !idle_.empty() || open_ < size_; });
      if (!idle_.empty()) {
        PGconn* c = idle_.back();
        idle_.pop_back();
        return c;
      }
      ++open_;
    }
    try {
      return Connect();
    } catch (...) {
      Release(nullptr);
      throw;
    }
  }
  // Returns a connection to the pool; nullptr (or a broken one) gives its slot back.
  void Release(PGconn* c) {
    std::lock_guard lock(mutex_);
    if (c && PQstatus(c) == CONNECTION_OK && PQtransactionStatus(c) == PQTRANS_IDLE) {
      idle_.push_back(c);
    } else {
      if (c) PQfinish(c);
      --open_;
    }
    available_.notify_one();
  }

  // Runs one statement; retries once on a new connection when the connection was broken.
  Result Exec(const char* sql, const std::vector<Param>& params = {}) {
    std::vector<const char*> values;
    std::vector<int> lengths, formats;
    for (const Param& p : params) {
      values.push_back(p.is_null ? nullptr : p.value.data());
      lengths.push_back(static_cast<int>(p.value.size()));
      formats.push_back(p.binary ? 1 : 0);
    }
    for (int attempt = 0;; ++attempt) {
      PGconn* c = Acquire();
      PGresult* r = PQexecParams(c, sql, static_cast<int>(params.size()), nullptr, values.data(),
                                 lengths.data(), formats.data(), /*resultFormat=*/1);
      const ExecStatusType status = PQresultStatus(r);
      if (status == PGRES_COMMAND_OK || status == PGRES_TUPLES_OK) {
        Release(c);
        return Result(r);
      }
      const std::string why = TrimMessage(r ? PQresultErrorMessage(r) : PQerrorMessage(c));
      PQclear(r);
      const bool broken = PQstatus(c) == CONNECTION_BAD;
      Release(c);
      if (broken && attempt == 0) continue;
      throw StoreError("run store (PostgreSQL " + where_ + "): " + why);
    }
  }

 private:
  PGconn* Connect() {
    // The URL's own connect_timeout wins (later keywords override earlier ones).
    const char* keys[] = {"connect_timeout", "dbname", "fallback_application_name", nullptr};
    const char* values[] = {kConnectTimeoutSeconds, conninfo_.c_str(), "srblab", nullptr};
    PGconn* c = PQconnectdbParams(keys, values, /*expand_dbname=*/1);
    if (PQstatus(c) != CONNECTION_OK) {
      const std::string why = TrimMessage(PQerrorMessage(c));
      PQfinish(c);
      throw StoreError("cannot connect to PostgreSQL " + where_ + ": " + why);
    }
    PQsetNoticeProcessor(
        c, [](void*, const char*) {}, nullptr);
    return c;
  }

  const std::string conninfo_;
  const std::string where_;
  const int size_;
  std::mutex mutex_;
  std::condition_variable available_;
  std::vector<PGconn*> idle_;
  int open_ = 0;
};

// "user@host:port/dbname" from a URL or conninfo, without the password, for messages.
inline std::string DescribeConninfo(const std::string& conninfo) {
  char* err = nullptr;
  PQconninfoOption* options = PQconninfoParse(conninfo.c_str(), &err);
  if (!options) {
    const std::string why = err ? TrimMessage(err) : "out of memory";
    PQfreemem(err);
    throw StoreError("invalid PostgreSQL connection string: " + why);
  }
  std::string user, host, port, dbname;
  for (PQconninfoOption* o = options; o->keyword; ++o) {
    const std::string value = o->val ? o->val : "";
    const std::string key = o->keyword;
    if (key == "user") user = value;
    if (key == "host" || (key == "hostaddr" && host.empty())) host = value;
    if (key == "port") port = value;
    if (key == "dbname") dbname = value;
  }
  PQconninfoFree(options);
  std::string where = user.empty() ? "" : user + "@";
  where += host.empty() ? "localhost" : host;
  if (!port.empty()) where += ":" + port;
  return where + "/" + (dbname.empty() ? "(default db)" : dbname);
}

}  // namespace srblab::server::postgres
