#include "wbmo/common/json.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "wbmo/common/error.h"

namespace wbmo {
namespace {

// 1-based line of byte offset `byte` (1-based, as nlohmann reports it) in `text`.
int LineOfByte(const std::string& text, std::size_t byte) {
  const std::size_t end = std::min(text.size(), byte > 0 ? byte - 1 : 0);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + end, '\n'));
}

// nlohmann's message without its "[json.exception.parse_error.101] parse error at line 1,
// column 2: " prefix (the line is in our context).
std::string Reason(const std::string& what) {
  std::string s = what;
  const auto bracket = s.find("] ");
  if (s.rfind("[json.exception.", 0) == 0 && bracket != std::string::npos)
    s = s.substr(bracket + 2);
  const auto colon = s.find(": ");
  if (s.rfind("parse error", 0) == 0 && colon != std::string::npos) s = s.substr(colon + 2);
  return s;
}

}  // namespace

nlohmann::json ParseJson(const std::string& text, const std::string& name) {
  // Keys seen in each open object, to reject a key given twice.
  std::vector<std::set<std::string>> keys;
  std::string duplicate;
  const nlohmann::json::parser_callback_t check = [&](int, nlohmann::json::parse_event_t event,
                                                      nlohmann::json& parsed) {
    using E = nlohmann::json::parse_event_t;
    if (event == E::object_start) keys.emplace_back();
    if (event == E::object_end && !keys.empty()) keys.pop_back();
    if (event == E::key && !keys.empty() && !keys.back().insert(parsed.get<std::string>()).second &&
        duplicate.empty())
      duplicate = parsed.get<std::string>();
    return true;
  };
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text, check);
  } catch (const nlohmann::json::parse_error& e) {
    Fail({name, LineOfByte(text, e.byte), ""}, "invalid JSON: {}", Reason(e.what()));
  } catch (const nlohmann::json::out_of_range& e) {
    // "number overflow parsing '1e309'": find the number's line.
    const std::string what = e.what();
    const auto q1 = what.find('\''), q2 = what.rfind('\'');
    int line = 0;
    if (q1 != std::string::npos && q2 > q1) {
      const auto at = text.find(what.substr(q1 + 1, q2 - q1 - 1));
      if (at != std::string::npos) line = LineOfByte(text, at + 1);
    }
    Fail({name, line, ""}, "invalid JSON: {} (not a finite double)", Reason(what));
  } catch (const nlohmann::json::exception& e) {
    Fail({name, 0, ""}, "invalid JSON: {}", Reason(e.what()));
  }
  if (!duplicate.empty()) Fail({name, 0, duplicate}, "duplicate key (given twice in one object)");
  return j;
}

nlohmann::json LoadJsonFile(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    Fail({file.string(), 0, ""}, "is a directory, expected a JSON file");
  std::ifstream in(file);
  if (!in) Fail({file.string(), 0, ""}, "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseJson(ss.str(), file.string());
}

nlohmann::json NamedValues(const std::vector<std::string>& names, const Vec& x) {
  nlohmann::json j = nlohmann::json::object();
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const std::string key = i < static_cast<Eigen::Index>(names.size())
                                ? names[static_cast<std::size_t>(i)]
                                : fmt::format("x{}", i);
    j[key] = std::isfinite(x[i]) ? nlohmann::json(x[i]) : nlohmann::json(nullptr);
  }
  return j;
}

Vec ReadNamedValues(const nlohmann::json& j, const std::vector<std::string>& names,
                    const std::string& file) {
  const auto n = static_cast<Eigen::Index>(names.size());
  Vec x(n);
  // `where` names the array: "x", or "" for a file that is the array (then the error names
  // line 1, where the top-level value starts).
  auto from_array = [&](const nlohmann::json& a, const std::string& where) {
    if (!a.is_array() || static_cast<Eigen::Index>(a.size()) != n)
      throw Error({file, where.empty() ? 1 : 0, where},
                  fmt::format("expected an array of {} numbers, got {}", n,
                              a.is_array() ? std::to_string(a.size()) : a.type_name()));
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto& v = a[static_cast<std::size_t>(i)];
      if (!v.is_number())
        throw Error({file, 0, fmt::format("{}[{}]", where, i)}, "expected a number, got " + v.dump());
      x[i] = v.get<double>();
    }
  };
  const std::string all = fmt::format("{}", fmt::join(names, ", "));
  if (j.is_array()) {
    from_array(j, "");
  } else if (j.is_object() && j.contains("x")) {
    for (const auto& [key, value] : j.items())
      if (key != "x")
        throw Error({file, 0, key}, "unknown key (an object with \"x\" holds nothing else)");
    from_array(j["x"], "x");
  } else if (j.is_object()) {
    for (const auto& [key, value] : j.items())
      if (std::find(names.begin(), names.end(), key) == names.end())
        throw Error({file, 0, key}, "unknown key (the variables are " + all + ")");
    for (Eigen::Index i = 0; i < n; ++i) {
      const std::string& name = names[static_cast<std::size_t>(i)];
      if (j.contains(name) && !j[name].is_number())
        throw Error({file, 0, name}, "expected a number, got " + j[name].dump());
      if (!j.contains(name))
        throw Error({file, 0, name},
                    "missing variable (expected a number for every variable: " + all + ")");
      x[i] = j[name].get<double>();
    }
  } else {
    throw Error({file, 1, ""},
                std::string("expected an array or an object of weights, got ") + j.type_name());
  }
  if (!x.allFinite()) throw Error({file, 0, ""}, "weights must be finite");
  return x;
}

}  // namespace wbmo
