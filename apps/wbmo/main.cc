// wbmo: whole-body movement optimization from retargeted human motions.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <new>

#include <fmt/format.h>

#include "command.h"
#include "wbmo/common/data_dir.h"
#include "wbmo/common/error.h"

namespace wbmo::app {

std::vector<CommandEntry>& Commands() {
  static std::vector<CommandEntry> commands;
  return commands;
}

bool RegisterCommand(const std::string& name, AddCommandFn add) {
  Commands().push_back({name, std::move(add)});
  return true;
}

// Invalid UTF-8 in a string (a robot or segment name from a file) becomes U+FFFD, so the output
// stays valid JSON instead of throwing nlohmann's type_error.316.
void PrintJson(const nlohmann::json& j) {
  std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << std::endl;
}

CLI::Validator IntegerIn(long lo, long hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        char* end = nullptr;
        errno = 0;
        const long v = std::strtol(text.c_str(), &end, 10);
        if (text.empty() || *end != '\0' || errno == ERANGE || v < lo || v > hi)
          return fmt::format("expected an integer in [{}, {}], got '{}'", lo, hi, text);
        return "";
      },
      fmt::format("INT in [{}, {}]", lo, hi));
}

CLI::Validator NumberIn(double lo, double hi, bool lo_open) {
  const std::string range = fmt::format("{}{:g}, {:g}]", lo_open ? "(" : "[", lo, hi);
  return CLI::Validator(
      [lo, hi, lo_open, range](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        const bool above_lo = lo_open ? v > lo : v >= lo;
        if (text.empty() || *end != '\0' || !std::isfinite(v) || !above_lo || !(v <= hi))
          return fmt::format("expected a finite number in {}, got '{}'", range, text);
        return "";
      },
      "FLOAT in " + range);
}

void RunPlotScript(const std::string& script, const std::vector<std::string>& args) {
  // Debian's interpreter: python3-matplotlib is installed for it (a PATH python may lack it).
  std::string cmd = "/usr/bin/python3 '" + DataPath("scripts/plot/" + script).string() + "'";
  for (const auto& a : args) cmd += " '" + a + "'";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) throw Error(fmt::format("plot script {} failed (exit {})", script, rc));
}

}  // namespace wbmo::app

int main(int argc, char** argv) {
  CLI::App app{"wbmo: humanoid whole-body movement optimization from retargeted human motions"};
  app.set_version_flag("--version", std::string("wbmo ") + WBMO_VERSION);
  app.require_subcommand(1);
  auto& commands = wbmo::app::Commands();
  std::sort(commands.begin(), commands.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  for (const auto& c : commands) c.add(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0 as CLI11 prints them; every usage error is one line, exit 1.
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "wbmo: error: %s (see --help)\n", e.what());
    return 1;
  } catch (const wbmo::Error& e) {
    std::fprintf(stderr, "wbmo: error: %s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    // The readers bound every count they allocate for; this is a safety net.
    std::fprintf(stderr,
                 "wbmo: error: out of memory (std::bad_alloc): a count or size in the input may "
                 "be far too large\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wbmo: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
