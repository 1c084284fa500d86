#include "karc/bench/database.hpp"

#include "karc/io/error.hpp"

#include <concepts>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sqlite3.h>
#include <unistd.h>

namespace karc::bench {

namespace fs = std::filesystem;

namespace {

constexpr const char *kSchemaVersion = "1";

constexpr const char *kSchema = R"sql(
CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS runs(id INTEGER PRIMARY KEY, started TEXT, finished TEXT, host TEXT, cpu TEXT,
  cores INTEGER, memory_mib REAL, os TEXT, karc_version TEXT, shard TEXT, jobs INTEGER, threads INTEGER,
  load_start REAL, load_end REAL);
CREATE TABLE IF NOT EXISTS cases(name TEXT PRIMARY KEY, grp TEXT, scenario TEXT, model TEXT, origin TEXT,
  robots INTEGER, straight_cost REAL, straight_makespan REAL, error TEXT);
CREATE TABLE IF NOT EXISTS planners(label TEXT PRIMARY KEY, planner TEXT, options TEXT);
CREATE TABLE IF NOT EXISTS trials(idx INTEGER PRIMARY KEY, key TEXT UNIQUE NOT NULL, kind TEXT NOT NULL,
  case_name TEXT NOT NULL, planner TEXT NOT NULL, seed INTEGER, robot INTEGER, status TEXT NOT NULL,
  runtime REAL, wall_time REAL, cpu_time REAL, first_solution_time REAL, cost REAL, makespan REAL, conflicts REAL,
  peak_memory_mib REAL, exit_code INTEGER, signal INTEGER, message TEXT, stats TEXT, run_id INTEGER);
)sql";

constexpr const char *kTrialColumns =
    "idx, key, kind, case_name, planner, seed, robot, status, runtime, wall_time, cpu_time, first_solution_time, cost, "
    "makespan, conflicts, peak_memory_mib, exit_code, signal, message, stats, run_id";

/// A prepared statement with typed binds and reads; NaN is stored as NULL and read back as NaN.
class Stmt {
public:
  Stmt(sqlite3 *db, const std::string &sql, const std::string &path) : db_(db), path_(path) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s_, nullptr) != SQLITE_OK)
      inputError(path, 0, "", std::string("database error: ") + sqlite3_errmsg(db));
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt &) = delete;
  Stmt &operator=(const Stmt &) = delete;

  Stmt &bind(int i, const std::string &v) {
    sqlite3_bind_text(s_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Stmt &bind(int i, double v) {
    if (std::isnan(v))
      sqlite3_bind_null(s_, i);
    else
      sqlite3_bind_double(s_, i, v);
    return *this;
  }
  Stmt &bind(int i, long long v) {
    sqlite3_bind_int64(s_, i, v);
    return *this;
  }
  /// Next row (true) or done (false).
  bool step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW)
      return true;
    if (rc != SQLITE_DONE)
      inputError(path_, 0, "", std::string("database error: ") + sqlite3_errmsg(db_));
    return false;
  }
  std::string text(int i) const {
    const unsigned char *t = sqlite3_column_text(s_, i);
    return t ? reinterpret_cast<const char *>(t) : "";
  }
  double real(int i) const { return sqlite3_column_type(s_, i) == SQLITE_NULL ? kNone : sqlite3_column_double(s_, i); }
  long long integer(int i) const { return sqlite3_column_int64(s_, i); }

  /// Every remaining row, each made by `row(*this)`.
  template <class F> auto all(F row) {
    std::vector<decltype(row(*this))> out;
    while (step())
      out.push_back(row(*this));
    return out;
  }
  /// Binds the values to parameters 1, 2, ... in order (integers as 64-bit integers).
  template <class... T> Stmt &bindAll(const T &...values) {
    int i = 0;
    (bindValue(++i, values), ...);
    return *this;
  }
  /// Reads the current row's columns 0, 1, ... into the fields in order.
  template <class... T> void read(T &...fields) const {
    int i = 0;
    (readValue(i++, fields), ...);
  }

private:
  void bindValue(int i, const std::string &v) { bind(i, v); }
  void bindValue(int i, double v) { bind(i, v); }
  template <std::integral I> void bindValue(int i, I v) { bind(i, static_cast<long long>(v)); }
  void readValue(int i, std::string &v) const { v = text(i); }
  void readValue(int i, double &v) const { v = real(i); }
  template <std::integral I> void readValue(int i, I &v) const { v = static_cast<I>(integer(i)); }

  sqlite3 *db_;
  const std::string &path_;
  sqlite3_stmt *s_ = nullptr;
};

} // namespace

Database::Database(const std::string &path, Mode mode) : path_(path) {
  std::error_code ec;
  if (fs::is_directory(path, ec))
    inputError(path, 0, "", "is a directory, not a database");
  if (mode == Mode::Read && !fs::is_regular_file(path, ec))
    inputError(path, 0, "", "no such database");
  const int flags = mode == Mode::Read ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    inputError(path, 0, "", "cannot open database: " + msg);
  }
  sqlite3_busy_timeout(db_, 10000);
  try {
    if (mode == Mode::Write)
      exec(kSchema);
    else
      exec("SELECT 1 FROM meta LIMIT 1; SELECT 1 FROM trials LIMIT 1");
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

Database::~Database() { sqlite3_close(db_); }

void Database::exec(const std::string &sql) const {
  char *err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    const bool foreign =
        msg.find("not a database") != std::string::npos || msg.find("no such table") != std::string::npos;
    inputError(path_, 0, "", (foreign ? "not a karc results database: " : "database error: ") + msg);
  }
}

std::string Database::meta(const std::string &key) const {
  Stmt s(db_, "SELECT value FROM meta WHERE key = ?", path_);
  s.bind(1, key);
  return s.step() ? s.text(0) : "";
}

void Database::initialize(const Experiment &ex, const std::string &experimentText) {
  const std::string have = meta("fingerprint");
  if (!have.empty()) {
    if (meta("schema_version") != kSchemaVersion)
      inputError(path_, 0, "schema_version",
                 "written by another karc version (schema " + meta("schema_version") + ", this karc reads " +
                     kSchemaVersion + ")");
    if (have != ex.fingerprint)
      inputError(path_, 0, "experiment",
                 "holds results of a different experiment (cases, planners, seeds or limits differ from " + ex.file +
                     "); give another output folder");
    return;
  }
  exec("BEGIN");
  try {
    const std::pair<const char *, std::string> rows[] = {
        {"schema_version", kSchemaVersion},
        {"name", ex.name},
        {"description", ex.description},
        {"experiment", experimentText},
        {"fingerprint", ex.fingerprint},
        {"time_limit", formatDouble(ex.timeLimit)},
        {"memory_limit_mib", formatDouble(ex.memoryLimit)},
        {"grace", formatDouble(ex.grace)},
        {"trials", std::to_string(ex.trials.size())},
        {"free_flow", ex.freeFlow ? "true" : "false"},
    };
    for (const auto &[k, v] : rows) {
      Stmt s(db_, "INSERT INTO meta(key, value) VALUES (?, ?)", path_);
      s.bind(1, k).bind(2, v).step();
    }
    for (const Case &c : ex.cases) {
      Stmt s(db_,
             "INSERT INTO cases(name, grp, scenario, model, origin, robots, straight_cost, straight_makespan, error) "
             "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)",
             path_);
      s.bindAll(c.name, c.group, c.scenario, c.model, c.origin, c.robots, c.error.empty() ? c.straightCost : kNone,
                c.error.empty() ? c.straightMakespan : kNone, c.error)
          .step();
    }
    for (const PlannerConfig &p : ex.planners) {
      Stmt s(db_, "INSERT INTO planners(label, planner, options) VALUES (?, ?, ?)", path_);
      s.bind(1, p.label).bind(2, p.planner).bind(3, nlohmann::json(p.options).dump()).step();
    }
    exec("COMMIT");
  } catch (...) {
    exec("ROLLBACK");
    throw;
  }
}

int Database::beginRun(const RunRow &r) {
  Stmt s(db_,
         "INSERT INTO runs(started, host, cpu, cores, memory_mib, os, karc_version, shard, jobs, threads, load_start) "
         "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
         path_);
  s.bindAll(r.started, r.host, r.cpu, r.cores, r.memoryMiB, r.os, r.karcVersion, r.shard, r.jobs, r.threads,
            r.loadStart)
      .step();
  return static_cast<int>(sqlite3_last_insert_rowid(db_));
}

void Database::endRun(int id, double loadEnd) {
  Stmt s(db_, "UPDATE runs SET finished = strftime('%Y-%m-%dT%H:%M:%SZ', 'now'), load_end = ? WHERE id = ?", path_);
  s.bind(1, loadEnd).bind(2, static_cast<long long>(id)).step();
}

void Database::record(const TrialRow &t) {
  Stmt s(db_,
         std::string("INSERT OR REPLACE INTO trials(") + kTrialColumns +
             ") VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
         path_);
  s.bindAll(t.index, t.key, t.kind, t.caseName, t.planner, t.seed, t.robot, t.status, t.runtime, t.wallTime, t.cpuTime,
            t.firstSolution, t.cost, t.makespan, t.conflicts, t.peakMemory, t.exitCode, t.signal, t.message, t.stats,
            t.runId)
      .step();
}

std::set<std::string> Database::doneKeys() const {
  std::set<std::string> out;
  Stmt s(db_, "SELECT key FROM trials", path_);
  while (s.step())
    out.insert(s.text(0));
  return out;
}

std::vector<RunRow> Database::runs() const {
  return Stmt(db_,
              "SELECT id, started, finished, host, cpu, cores, memory_mib, os, karc_version, shard, jobs, threads, "
              "load_start, load_end FROM runs ORDER BY id",
              path_)
      .all([](const Stmt &s) {
        RunRow r;
        s.read(r.id, r.started, r.finished, r.host, r.cpu, r.cores, r.memoryMiB, r.os, r.karcVersion, r.shard, r.jobs,
               r.threads, r.loadStart, r.loadEnd);
        return r;
      });
}

std::vector<CaseRow> Database::cases() const {
  return Stmt(db_,
              "SELECT name, grp, scenario, model, origin, robots, straight_cost, straight_makespan, error FROM cases "
              "ORDER BY rowid",
              path_)
      .all([](const Stmt &s) {
        CaseRow c;
        s.read(c.name, c.group, c.scenario, c.model, c.origin, c.robots, c.straightCost, c.straightMakespan, c.error);
        return c;
      });
}

std::vector<PlannerRow> Database::planners() const {
  return Stmt(db_, "SELECT label, planner, options FROM planners ORDER BY rowid", path_).all([](const Stmt &s) {
    return PlannerRow{s.text(0), s.text(1), s.text(2)};
  });
}

std::vector<TrialRow> Database::trials() const {
  return Stmt(db_, std::string("SELECT ") + kTrialColumns + " FROM trials ORDER BY idx", path_).all([](const Stmt &s) {
    TrialRow t;
    s.read(t.index, t.key, t.kind, t.caseName, t.planner, t.seed, t.robot, t.status, t.runtime, t.wallTime, t.cpuTime,
           t.firstSolution, t.cost, t.makespan, t.conflicts, t.peakMemory, t.exitCode, t.signal, t.message, t.stats,
           t.runId);
    return t;
  });
}

size_t mergeDatabases(const std::vector<std::string> &inputs, const std::string &output, size_t *duplicates) {
  if (inputs.empty())
    inputError("merge", 0, "", "no input databases");
  std::string fingerprint;
  for (const std::string &in : inputs) {
    const Database d(in, Database::Mode::Read);
    const std::string f = d.meta("fingerprint");
    if (f.empty())
      inputError(in, 0, "", "not a karc results database (no experiment in it)");
    if (fingerprint.empty())
      fingerprint = f;
    else if (f != fingerprint)
      inputError(in, 0, "experiment", "holds a different experiment from " + inputs.front());
  }
  const fs::path target(output);
  const fs::path tmp = target.parent_path() / (".tmp." + target.filename().string() + "." + std::to_string(::getpid()));
  std::error_code ec;
  fs::remove(tmp, ec);
  size_t rows = 0, dup = 0;
  try {
    {
      Database out(tmp.string());
      auto quoted = [](const std::string &s) {
        std::string q = "'";
        for (char c : s)
          q += c == '\'' ? std::string("''") : std::string(1, c);
        return q + "'";
      };
      for (size_t i = 0; i < inputs.size(); ++i) {
        out.exec("ATTACH DATABASE " + quoted(inputs[i]) + " AS src");
        out.exec("BEGIN");
        if (i == 0)
          out.exec("INSERT INTO meta SELECT * FROM src.meta; INSERT INTO cases SELECT * FROM src.cases; "
                   "INSERT INTO planners SELECT * FROM src.planners;");
        out.exec("CREATE TEMP TABLE off AS SELECT COALESCE(MAX(id), 0) AS o FROM main.runs;"
                 "INSERT INTO main.runs SELECT id + (SELECT o FROM off), started, finished, host, cpu, cores, "
                 "memory_mib, os, karc_version, shard, jobs, threads, load_start, load_end FROM src.runs;"
                 "INSERT OR IGNORE INTO main.trials SELECT idx, key, kind, case_name, planner, seed, robot, status, "
                 "runtime, wall_time, cpu_time, first_solution_time, cost, makespan, conflicts, peak_memory_mib, "
                 "exit_code, signal, message, stats, run_id + (SELECT o FROM off) FROM src.trials;"
                 "DROP TABLE off;");
        out.exec("COMMIT");
        out.exec("DETACH DATABASE src");
      }
      rows = out.trials().size();
    }
    for (const std::string &in : inputs)
      dup += Database(in, Database::Mode::Read).trials().size();
    dup -= rows;
    fs::rename(tmp, target, ec);
    if (ec)
      inputError(output, 0, "", "cannot write: " + ec.message());
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  if (duplicates)
    *duplicates = dup;
  return rows;
}

} // namespace karc::bench
