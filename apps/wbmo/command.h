// Subcommand registry of the `wbmo` tool.
//
// Each apps/wbmo/<name>_cmd.cc registers one top-level subcommand with
//   WBMO_REGISTER_COMMAND(model, AddModelCommand);
// where AddModelCommand(CLI::App& root) adds the subcommand and its callback.
// Callbacks throw wbmo::Error on bad input; main() prints it on stderr and
// exits with status 1.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace wbmo::app {

using AddCommandFn = std::function<void(CLI::App&)>;

struct CommandEntry {
  std::string name;
  AddCommandFn add;
};

std::vector<CommandEntry>& Commands();
bool RegisterCommand(const std::string& name, AddCommandFn add);

// Prints one JSON object on stdout (the --json contract of every information subcommand).
void PrintJson(const nlohmann::json& j);

// Runs <data folder>/scripts/plot/<script> (common/data_dir.h) with python3 and the given arguments; throws on failure.
void RunPlotScript(const std::string& script, const std::vector<std::string>& args);

// Option validators with a readable range in their message, e.g.
//   --budget: expected an integer in [1, 10000000], got '0'
//   --initial-step: expected a finite number in (0, 1], got 'nan'
// (CLI::Range prints DBL_MAX in full and lets NaN through.)
CLI::Validator IntegerIn(long lo, long hi);
// [lo, hi], or (lo, hi] with lo_open.
CLI::Validator NumberIn(double lo, double hi, bool lo_open = false);

}  // namespace wbmo::app

#define WBMO_REGISTER_COMMAND(name, fn) \
  static const bool wbmo_registered_##name = ::wbmo::app::RegisterCommand(#name, fn)
