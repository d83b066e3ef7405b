// Resumable storage of a campaign: one JSON file per finished unit, written at once.
//
//   out/campaign.json          manifest: config hash, problem, spec, sets (written once)
//   out/units/<id>.json        one finished unit (record + history), <id> = Unit::Id()
//
//   out/campaign.lock          held (flock, exclusive) by the one process that runs the campaign;
//                              holds that process's pid and host
//
// Every file is written to a temporary name in the same folder (<name>.tmp-<pid>-<n>), flushed
// with fsync, renamed over the final name (rename is atomic on POSIX) and the folder is fsynced,
// so a process killed at any moment leaves either no unit file or a complete one.
//
// Concurrency: one process per campaign folder. Opening the store takes an exclusive flock on
// out/campaign.lock; a second process (or a second store in the same process) is refused with
// an error naming the folder and the holder's pid. Under MPI only rank 0 opens the store; the
// other ranks send their records to it (scheduler.h). When the store is opened, a temporary
// under out/units is removed only when its owner (the pid in its name) is this process or no
// longer exists on this host; a live process's temporary is left alone.
//
// A unit counts as finished iff its file exists, parses, passes UnitRecordProblem (the schema
// of RunUnit's record, for that unit) and carries the campaign's config hash. A file that fails
// is reported on stderr (file and what is wrong) and the unit runs again.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wbmo/bench/spec.h"
#include "wbmo/bench/unit.h"

namespace wbmo::bench {

// Writes `text` to `file` atomically (temporary + fsync + rename); creates parent folders.
void WriteFileAtomically(const std::filesystem::path& file, const std::string& text);

// Reads and parses a JSON file; throws wbmo::Error naming the file.
nlohmann::json ReadJsonFile(const std::filesystem::path& file);

// What is wrong with `record` as the stored record of `unit` (RunUnit's schema: every field
// with its type, the unit's id, set, algorithm, seed and budget, a history of `evaluations`
// entries), or "" when nothing is. `unit` may be null: then only the schema is checked.
std::string UnitRecordProblem(const nlohmann::json& record, const Unit* unit);

// Parses the text of a unit file and checks it with UnitRecordProblem; throws wbmo::Error naming
// `file` and what is wrong (not JSON, or the first schema violation).
nlohmann::json ParseUnitRecord(const std::string& text, const std::string& file, const Unit* unit);

class UnitStore {
 public:
  // Opens (creating) `out` and locks it (header). Throws wbmo::Error when another process holds
  // the lock, or when out/campaign.json exists with another config hash (naming both hashes and
  // what to do); otherwise writes it (first run) and removes dead processes' temporaries.
  UnitStore(std::filesystem::path out, const std::string& config_hash,
            const nlohmann::json& manifest);
  ~UnitStore();  // releases the lock
  UnitStore(const UnitStore&) = delete;
  UnitStore& operator=(const UnitStore&) = delete;

  const std::filesystem::path& out() const { return out_; }
  std::filesystem::path PathOf(const Unit& unit) const;

  // The finished record of a unit, if any. A file that does not parse or fails the schema is
  // reported on stderr (file, what is wrong) and treated as unfinished (the rerun replaces it);
  // one with another config hash throws.
  std::optional<nlohmann::json> Load(const Unit& unit) const;
  // Stores a finished unit (record with "config_hash").
  void Write(const Unit& unit, const nlohmann::json& record) const;

 private:
  std::filesystem::path out_;
  std::string hash_;
  int lock_fd_ = -1;
};

}  // namespace wbmo::bench
