#include "wbmo/common/table.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "wbmo/common/error.h"

namespace wbmo {
namespace {

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> SplitComma(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(Trim(item));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

}  // namespace

Eigen::Index Table::ColumnIndex(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<Eigen::Index>(i);
  Fail({source, 0, name}, "no such column");
}

bool Table::HasColumn(const std::string& name) const {
  for (const auto& c : columns)
    if (c == name) return true;
  return false;
}

Vec Table::Column(const std::string& name) const { return data.col(ColumnIndex(name)); }

bool Table::HasMeta(const std::string& key) const {
  for (const auto& kv : meta)
    if (kv.first == key) return true;
  return false;
}

const std::string& Table::Meta(const std::string& key) const {
  for (const auto& kv : meta)
    if (kv.first == key) return kv.second;
  Fail({source, 0, key}, "missing metadata line '# {}: ...'", key);
}

double Table::MetaNumber(const std::string& key) const {
  const std::string& v = Meta(key);
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (end == v.c_str() || *end != '\0' || !std::isfinite(x))
    Fail({source, 0, key}, "expected a finite number, got '{}'", v);
  return x;
}

void Table::SetMeta(const std::string& key, const std::string& value) {
  for (auto& kv : meta)
    if (kv.first == key) {
      kv.second = value;
      return;
    }
  meta.emplace_back(key, value);
}

Table ReadCsv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) Fail({file.string(), 0, ""}, "cannot open file");
  Table t;
  t.source = file.string();
  std::vector<std::vector<double>> rows;
  std::string line;
  int lineno = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string s = Trim(line);
    if (s.empty()) continue;
    if (s[0] == '#') {
      if (have_header) Fail({t.source, lineno, ""}, "metadata line after the header");
      const auto colon = s.find(':');
      if (colon == std::string::npos) continue;  // a plain comment
      t.meta.emplace_back(Trim(s.substr(1, colon - 1)), Trim(s.substr(colon + 1)));
      continue;
    }
    if (!have_header) {
      t.columns = SplitComma(s);
      for (std::size_t i = 0; i < t.columns.size(); ++i) {
        if (t.columns[i].empty()) Fail({t.source, lineno, ""}, "empty column name in header");
        for (std::size_t k = 0; k < i; ++k)
          if (t.columns[k] == t.columns[i])
            Fail({t.source, lineno, t.columns[i]}, "column {} repeats column {}", i + 1, k + 1);
      }
      have_header = true;
      continue;
    }
    const auto items = SplitComma(s);
    if (items.size() != t.columns.size())
      Fail({t.source, lineno, ""}, "expected {} values, got {}", t.columns.size(), items.size());
    std::vector<double> row(items.size());
    for (std::size_t i = 0; i < items.size(); ++i) {
      char* end = nullptr;
      row[i] = std::strtod(items[i].c_str(), &end);
      if (items[i].empty() || *end != '\0')
        Fail({t.source, lineno, t.columns[i]}, "expected a number, got '{}'", items[i]);
      if (!std::isfinite(row[i]))
        Fail({t.source, lineno, t.columns[i]}, "value is not finite ('{}')", items[i]);
    }
    rows.push_back(std::move(row));
  }
  if (!have_header) Fail({t.source, lineno, ""}, "no header line (file empty or truncated)");
  t.data.resize(static_cast<Eigen::Index>(rows.size()),
                static_cast<Eigen::Index>(t.columns.size()));
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t c = 0; c < rows[r].size(); ++c)
      t.data(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = rows[r][c];
  return t;
}

void WriteCsv(const std::filesystem::path& file, const Table& table) {
  if (table.data.cols() != static_cast<Eigen::Index>(table.columns.size()))
    Fail({file.string(), 0, ""}, "table has {} columns but {} names", table.data.cols(),
         table.columns.size());
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  std::ofstream out(file);
  if (!out) Fail({file.string(), 0, ""}, "cannot write file");
  for (const auto& kv : table.meta) out << "# " << kv.first << ": " << kv.second << "\n";
  for (std::size_t i = 0; i < table.columns.size(); ++i)
    out << (i ? "," : "") << table.columns[i];
  out << "\n";
  out.precision(17);
  for (Eigen::Index r = 0; r < table.data.rows(); ++r) {
    for (Eigen::Index c = 0; c < table.data.cols(); ++c) out << (c ? "," : "") << table.data(r, c);
    out << "\n";
  }
  if (!out) Fail({file.string(), 0, ""}, "write failed");
}

}  // namespace wbmo
