#include "wbmo/bench/store.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "wbmo/common/error.h"

namespace wbmo::bench {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kTempMarker = ".tmp-";
constexpr const char* kLockFile = "campaign.lock";

std::atomic<unsigned long> temp_counter{0};

[[noreturn]] void FailErrno(const fs::path& file, const std::string& what) {
  Fail({file.string(), 0, ""}, "{}: {}", what, std::strerror(errno));
}

// Makes a rename in `dir` durable.
void SyncFolder(const fs::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) FailErrno(dir, "cannot open folder to flush it");
  const int rc = ::fsync(fd);
  const int saved = errno;
  ::close(fd);
  errno = saved;
  if (rc != 0 && errno != EINVAL) FailErrno(dir, "cannot flush folder");
}

// The pid in a temporary's name "<name>.tmp-<pid>-<n>", or -1.
long TempOwner(const std::string& name) {
  const std::size_t at = name.rfind(kTempMarker);
  if (at == std::string::npos) return -1;
  const char* begin = name.c_str() + at + std::strlen(kTempMarker);
  char* end = nullptr;
  const long pid = std::strtol(begin, &end, 10);
  if (end == begin || *end != '-' || pid <= 0) return -1;
  return pid;
}

// A temporary may go when this process made it or its owner no longer runs (on this host).
bool TempIsStale(const std::string& name) {
  const long pid = TempOwner(name);
  if (pid < 0) return false;  // not one of ours: leave it
  if (pid == static_cast<long>(::getpid())) return true;
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

std::string HostName() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "?";
  return buf;
}

// ---- Unit record schema ----

bool IsCount(const json& j) { return j.is_number_integer() && j.get<long long>() >= 0; }
bool IsNumberOrNull(const json& j) { return j.is_number() || j.is_null(); }

bool AllOf(const json& array, bool (*ok)(const json&)) {
  for (const auto& e : array)
    if (!ok(e)) return false;
  return true;
}

bool IsNumberRow(const json& j) { return j.is_array() && AllOf(j, IsNumberOrNull); }

}  // namespace

void WriteFileAtomically(const fs::path& file, const std::string& text) {
  if (file.has_parent_path()) fs::create_directories(file.parent_path());
  const fs::path tmp =
      file.string() + fmt::format("{}{}-{}", kTempMarker, ::getpid(), temp_counter.fetch_add(1));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) FailErrno(tmp, "cannot create file");
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      ::close(fd);
      ::unlink(tmp.c_str());
      FailErrno(tmp, "write failed");
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    ::unlink(tmp.c_str());
    FailErrno(tmp, "cannot flush file");
  }
  if (::rename(tmp.c_str(), file.c_str()) != 0) {
    ::unlink(tmp.c_str());
    FailErrno(file, "cannot rename temporary file into place");
  }
  SyncFolder(file.parent_path());
}

nlohmann::json ReadJsonFile(const fs::path& file) {
  std::ifstream in(file);
  if (!in) Fail({file.string(), 0, ""}, "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return nlohmann::json::parse(ss.str());
  } catch (const nlohmann::json::exception& e) {  // syntax, and numbers beyond double's range
    Fail({file.string(), 0, ""}, "not valid JSON: {}", e.what());
  }
}

std::string UnitRecordProblem(const json& r, const Unit* unit) {
  if (!r.is_object()) return fmt::format("expected a JSON object, found a {}", r.type_name());
  const auto need = [&](const char* key, bool (*ok)(const json&), const char* what) {
    const auto it = r.find(key);
    if (it == r.end()) return fmt::format("missing key '{}' ({})", key, what);
    if (!ok(*it)) return fmt::format("key '{}': expected {}, found {}", key, what, it->dump());
    return std::string();
  };
  const auto is_string = [](const json& j) { return j.is_string(); };
  const auto is_bool = [](const json& j) { return j.is_boolean(); };
  const auto is_object = [](const json& j) { return j.is_object(); };
  const auto is_number_map = [](const json& j) {
    if (!j.is_object()) return false;
    for (const auto& [k, v] : j.items())
      if (!IsNumberOrNull(v)) return false;
    return true;
  };
  const auto is_seconds = [](const json& j) { return j.is_number() && j.get<double>() >= 0.0; };
  struct Field {
    const char* key;
    bool (*ok)(const json&);
    const char* what;
  };
  const Field fields[] = {
      {"id", is_string, "a string"},
      {"problem", is_string, "a string"},
      {"set", is_string, "a string"},
      {"algorithm", is_string, "a string"},
      {"label", is_string, "a string"},
      {"seed", IsCount, "an integer >= 0"},
      {"budget", IsCount, "an integer >= 0"},
      {"F_initial", IsNumberOrNull, "a number or null"},
      {"F_star", IsNumberOrNull, "a number or null"},
      {"I", IsNumberOrNull, "a number or null"},
      {"feasible_start", is_bool, "true or false"},
      {"feasible_end", is_bool, "true or false"},
      {"status", is_string, "a string"},
      {"reason", is_string, "a string"},
      {"evaluations", IsCount, "an integer >= 0"},
      {"infeasible_evaluations", IsCount, "an integer >= 0"},
      {"bound_rejections", IsCount, "an integer >= 0"},
      {"wall_seconds", is_seconds, "a number >= 0"},
      {"best_weights", is_number_map, "an object of numbers"},
      {"initial_weights", is_number_map, "an object of numbers"},
      {"best_margins", is_number_map, "an object of numbers"},
      {"versions", is_object, "an object"},
      {"config_hash", is_string, "a string"},
      {"history", is_object, "an object"},
  };
  for (const Field& f : fields) {
    std::string p = need(f.key, f.ok, f.what);
    if (!p.empty()) return p;
  }
  if (unit != nullptr) {
    if (r["id"] != unit->Id())
      return fmt::format("key 'id': the file is unit {}'s, not {}'s", r["id"].dump(), unit->Id());
    if (r["set"] != unit->set || r["algorithm"] != unit->algorithm ||
        r["seed"].get<unsigned long long>() != unit->seed)
      return fmt::format("keys 'set', 'algorithm', 'seed' do not match unit {}", unit->Id());
    if (r["budget"].get<long long>() != unit->budget)
      return fmt::format("key 'budget': {} in the file, {} in the campaign", r["budget"].dump(),
                         unit->budget);
  }
  const long long evaluations = r["evaluations"].get<long long>();
  if (evaluations > r["budget"].get<long long>())
    return fmt::format("key 'evaluations': {} is more than the budget {}", evaluations,
                       r["budget"].dump());
  if (r["infeasible_evaluations"].get<long long>() > evaluations)
    return "key 'infeasible_evaluations': more than 'evaluations'";
  if (!r["F_star"].is_null() && !r["feasible_end"].get<bool>())
    return "key 'F_star': a value although 'feasible_end' is false";
  // The history: one entry per evaluation in each of f, feasible, g, x.
  const json& h = r["history"];
  const auto string_list = [](const json& j) {
    return j.is_array() && AllOf(j, [](const json& e) { return e.is_string(); });
  };
  for (const char* key : {"variables", "constraints"}) {
    const auto it = h.find(key);
    if (it == h.end() || !string_list(*it))
      return fmt::format("key 'history.{}': expected a list of names", key);
  }
  const std::size_t nx = h["variables"].size(), ng = h["constraints"].size();
  for (const char* key : {"f", "feasible", "g", "x"}) {
    const auto it = h.find(key);
    if (it == h.end() || !it->is_array())
      return fmt::format("key 'history.{}': expected a list", key);
    if (static_cast<long long>(it->size()) != evaluations)
      return fmt::format("key 'history.{}': {} entries for {} evaluations", key, it->size(),
                         evaluations);
  }
  if (!AllOf(h["f"], IsNumberOrNull)) return "key 'history.f': expected numbers";
  for (const auto& e : h["feasible"])
    if (!(e == 0 || e == 1)) return "key 'history.feasible': expected 0 or 1 per entry";
  for (const auto& e : h["g"])
    if (!IsNumberRow(e) || e.size() != ng)
      return fmt::format("key 'history.g': expected rows of {} numbers", ng);
  for (const auto& e : h["x"])
    if (!IsNumberRow(e) || e.size() != nx)
      return fmt::format("key 'history.x': expected rows of {} numbers", nx);
  return "";
}

json ParseUnitRecord(const std::string& text, const std::string& file, const Unit* unit) {
  json record;
  try {
    record = json::parse(text);
  } catch (const json::exception& e) {  // syntax, and numbers beyond double's range
    Fail({file, 0, ""}, "not valid JSON: {}", e.what());
  }
  const std::string problem = UnitRecordProblem(record, unit);
  if (!problem.empty()) Fail({file, 0, ""}, "not a unit record: {}", problem);
  return record;
}

UnitStore::UnitStore(fs::path out, const std::string& config_hash, const nlohmann::json& manifest)
    : out_(std::move(out)), hash_(config_hash) {
  fs::create_directories(out_ / "units");

  // One process per folder.
  const fs::path lock_file = out_ / kLockFile;
  lock_fd_ = ::open(lock_file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) FailErrno(lock_file, "cannot open the campaign's lock file");
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const int saved = errno;
    std::string holder;
    {
      std::ifstream in(lock_file);
      std::getline(in, holder);
    }
    ::close(lock_fd_);
    lock_fd_ = -1;
    if (saved != EWOULDBLOCK) {
      errno = saved;
      FailErrno(lock_file, "cannot lock the campaign folder");
    }
    Fail({out_.string(), 0, ""},
         "this campaign folder is in use by another wbmo process ({}); wait for it to finish, "
         "or use another --out folder",
         holder.empty() ? std::string("pid unknown") : holder);
  }
  const std::string me = fmt::format("pid {} on host {}\n", ::getpid(), HostName());
  if (::ftruncate(lock_fd_, 0) != 0 || ::pwrite(lock_fd_, me.data(), me.size(), 0) < 0) {
    ::close(lock_fd_);
    lock_fd_ = -1;
    FailErrno(lock_file, "cannot write the campaign's lock file");
  }

  try {
    const fs::path manifest_file = out_ / "campaign.json";
    if (fs::exists(manifest_file)) {
      const nlohmann::json old = ReadJsonFile(manifest_file);
      const std::string old_hash =
          old.is_object() && old.contains("config_hash") && old["config_hash"].is_string()
              ? old["config_hash"].get<std::string>()
              : std::string();
      if (old_hash != hash_) {
        Fail({manifest_file.string(), 0, "config_hash"},
             "this folder holds a campaign made with config hash {} (config {}), but the config "
             "and build given now hash to {}: its results would mix two experiments or two "
             "builds of wbmo. Use another --out folder, or delete this one to start over",
             old_hash.empty() ? std::string("(none)") : old_hash,
             old.is_object() ? old.value("config_file", std::string("?")) : std::string("?"),
             hash_);
      }
    } else {
      nlohmann::json m = manifest;
      m["config_hash"] = hash_;
      WriteFileAtomically(manifest_file, m.dump(2) + "\n");
    }
    // Temporaries of killed runs (never those of a live process).
    for (const auto& entry : fs::recursive_directory_iterator(out_ / "units")) {
      const std::string name = entry.path().filename().string();
      if (entry.is_regular_file() && TempIsStale(name)) {
        std::error_code ec;
        fs::remove(entry.path(), ec);
      }
    }
  } catch (...) {
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw;
  }
}

UnitStore::~UnitStore() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the flock
}

fs::path UnitStore::PathOf(const Unit& unit) const {
  return out_ / "units" / (unit.Id() + ".json");
}

std::optional<nlohmann::json> UnitStore::Load(const Unit& unit) const {
  const fs::path file = PathOf(unit);
  if (!fs::exists(file)) return std::nullopt;
  nlohmann::json record;
  try {
    std::ifstream in(file);
    if (!in) Fail({file.string(), 0, ""}, "cannot open file");
    std::stringstream ss;
    ss << in.rdbuf();
    record = ParseUnitRecord(ss.str(), file.string(), &unit);
  } catch (const Error& e) {
    std::fprintf(stderr, "wbmo: warning: %s; the unit runs again\n", e.what());
    return std::nullopt;
  }
  const std::string hash = record["config_hash"].get<std::string>();
  if (hash != hash_)
    Fail({file.string(), 0, "config_hash"}, "unit made with config hash {}, campaign has {}", hash,
         hash_);
  return record;
}

void UnitStore::Write(const Unit& unit, const nlohmann::json& record) const {
  WriteFileAtomically(PathOf(unit), record.dump() + "\n");
}

}  // namespace wbmo::bench
