// Strict JSON input files (ProMP files, weights files).
//
// LoadJsonFile reads and parses one file; every failure is one wbmo::Error naming the file and
// the line (syntax errors, a number that overflows a double) or the key (a key given twice in
// one object, which nlohmann::json would otherwise resolve silently to the last value), e.g.
//   p.json:3: invalid JSON: syntax error while parsing value - unexpected end of input
//   w.json: com_x[0]: duplicate key
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wbmo/common/types.h"

namespace wbmo {

nlohmann::json LoadJsonFile(const std::filesystem::path& file);
// The same for text; `name` stands in for the file in messages.
nlohmann::json ParseJson(const std::string& text, const std::string& name);

// Named values: a vector as the JSON object {"waist_z[0]": 0.64, ...}, the form of every
// weights and margins object wbmo writes (units, results, roll-outs). An entry beyond the
// names is "x<i>"; a non-finite value is null.
nlohmann::json NamedValues(const std::vector<std::string>& names, const Vec& x);

// Reads a vector of names.size() finite numbers back from `j`, which is one of
//   {"<name>": number, ...}  every name once and nothing else (NamedValues' form),
//   [number, ...]            names.size() numbers in order,
//   {"x": [number, ...]}     the same array under "x".
// Every failure is a wbmo::Error naming `file` and the key (or line 1 for the top level).
Vec ReadNamedValues(const nlohmann::json& j, const std::vector<std::string>& names,
                    const std::string& file);

}  // namespace wbmo
