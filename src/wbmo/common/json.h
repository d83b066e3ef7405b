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

#include <nlohmann/json.hpp>

namespace wbmo {

nlohmann::json LoadJsonFile(const std::filesystem::path& file);
// The same for text; `name` stands in for the file in messages.
nlohmann::json ParseJson(const std::string& text, const std::string& name);

}  // namespace wbmo
