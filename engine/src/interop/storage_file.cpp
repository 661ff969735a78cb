#include "eyesim/engine/storage_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

namespace eyesim {
namespace {

std::string_view trim(std::string_view s) {
  const auto not_space = [](char c) { return c != ' ' && c != '\t' && c != '\r' && c != '\n'; };
  while (!s.empty() && !not_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && !not_space(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_whitespace(std::string_view s) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r')) ++i;
    size_t j = i;
    while (j < s.size() && s[j] != ' ' && s[j] != '\t' && s[j] != '\r') ++j;
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

// Labels are tab-separated (a label may contain spaces); a label line without tabs is split on
// whitespace, as OpenSim's own reader does.
std::vector<std::string> split_labels(std::string_view s) {
  std::vector<std::string> out;
  if (s.find('\t') == std::string_view::npos) {
    for (auto f : split_whitespace(s)) out.emplace_back(f);
    return out;
  }
  size_t i = 0;
  while (i <= s.size()) {
    const size_t j = std::min(s.find('\t', i), s.size());
    const auto f = trim(s.substr(i, j - i));
    if (!f.empty()) out.emplace_back(f);
    i = j + 1;
  }
  return out;
}

std::optional<double> parse_number(std::string_view cell) {
  const std::string s(cell);
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0' || !std::isfinite(x)) return std::nullopt;
  return x;
}

std::optional<long> parse_count(std::string_view v) {
  const std::string s(trim(v));
  char* end = nullptr;
  const long n = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || n < 0) return std::nullopt;
  return n;
}

}  // namespace

std::optional<size_t> StorageTable::column(std::string_view label) const {
  for (size_t i = 0; i < labels.size(); ++i)
    if (labels[i] == label) return i;
  return std::nullopt;
}

size_t StorageTable::require_column(std::string_view label) const {
  if (auto i = column(label)) return *i;
  throw InputError(name, "no column \"" + std::string(label) + "\"");
}

StorageTable parse_storage(std::string_view text, const std::string& source_name) {
  StorageTable table;
  auto where = [&](size_t line) { return source_name + ":" + std::to_string(line); };
  std::optional<long> n_rows, n_columns;
  size_t line_no = 0, pos = 0;
  bool header_done = false;
  auto next_line = [&](std::string_view& line) {
    if (pos >= text.size()) return false;
    const size_t end = std::min(text.find('\n', pos), text.size());
    line = text.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = end + 1;
    ++line_no;
    return true;
  };
  std::string_view line;
  while (next_line(line)) {
    const auto t = trim(line);
    if (t == "endheader") {
      header_done = true;
      break;
    }
    const size_t eq = t.find('=');
    if (eq == std::string_view::npos) {
      if (line_no == 1) table.name = std::string(t);
      continue;  // free text in the header (OpenSim allows comments there)
    }
    const auto key = trim(t.substr(0, eq)), value = trim(t.substr(eq + 1));
    if (key == "nRows" || key == "datarows") {
      if (!(n_rows = parse_count(value))) throw InputError(where(line_no), "nRows must be a count, got \"" + std::string(value) + "\"");
    } else if (key == "nColumns" || key == "datacolumns") {
      if (!(n_columns = parse_count(value)))
        throw InputError(where(line_no), "nColumns must be a count, got \"" + std::string(value) + "\"");
    } else if (key == "inDegrees") {
      if (value == "yes") table.in_degrees = true;
      else if (value == "no") table.in_degrees = false;
      else throw InputError(where(line_no), "inDegrees must be yes or no, got \"" + std::string(value) + "\"");
    }
  }
  if (!header_done) throw InputError(where(line_no), "no \"endheader\" line: not an OpenSim storage file");

  // Label line: the first non-empty line after the header.
  line = {};
  while (next_line(line) && trim(line).empty()) {
  }
  if (trim(line).empty()) throw InputError(where(line_no), "no column labels after endheader");
  table.labels = split_labels(line);
  const size_t label_line = line_no;
  if (table.labels.front() != "time")
    throw InputError(where(label_line), "first column must be \"time\", got \"" + table.labels.front() + "\"");
  std::set<std::string> seen;
  for (const auto& l : table.labels)
    if (!seen.insert(l).second) throw InputError(where(label_line), "duplicate column \"" + l + "\"");
  if (n_columns && static_cast<size_t>(*n_columns) != table.labels.size())
    throw InputError(where(label_line), "header says nColumns=" + std::to_string(*n_columns) + " but there are " +
                                            std::to_string(table.labels.size()) + " column labels");

  const size_t n = table.labels.size();
  while (next_line(line)) {
    if (trim(line).empty()) continue;
    const auto cells = split_whitespace(line);
    if (cells.size() != n)
      throw InputError(where(line_no), "row has " + std::to_string(cells.size()) + " values, expected " +
                                           std::to_string(n) + " (one per column label)");
    std::vector<double> row(n);
    for (size_t i = 0; i < n; ++i) {
      const auto x = parse_number(cells[i]);
      if (!x)
        throw InputError(where(line_no), "column \"" + table.labels[i] + "\": \"" + std::string(cells[i]) +
                                             "\" is not a finite number");
      row[i] = *x;
    }
    if (!table.rows.empty() && !(row[0] > table.rows.back()[0]))
      throw InputError(where(line_no), "time " + std::string(cells[0]) + " does not increase (previous row " +
                                           std::to_string(table.rows.back()[0]) + ")");
    table.rows.push_back(std::move(row));
  }
  if (n_rows && static_cast<size_t>(*n_rows) != table.rows.size())
    throw InputError(where(line_no), "header says nRows=" + std::to_string(*n_rows) + " but the table has " +
                                         std::to_string(table.rows.size()) + " rows");
  return table;
}

StorageTable read_storage_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open storage file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_storage(ss.str(), path);
}

std::string write_storage(const StorageTable& table) {
  std::string out;
  if (!table.name.empty()) out += table.name + "\n";
  out += "version=1\nnRows=" + std::to_string(table.rows.size()) + "\nnColumns=" + std::to_string(table.labels.size()) +
         "\ninDegrees=" + (table.in_degrees ? "yes" : "no") + "\nendheader\n";
  for (size_t i = 0; i < table.labels.size(); ++i) out += (i ? "\t" : "") + table.labels[i];
  out += "\n";
  char buf[32];
  for (size_t r = 0; r < table.rows.size(); ++r) {
    const auto& row = table.rows[r];
    if (row.size() != table.labels.size())
      throw InputError(table.name, "row " + std::to_string(r) + " has " + std::to_string(row.size()) +
                                       " values for " + std::to_string(table.labels.size()) + " columns");
    for (size_t i = 0; i < row.size(); ++i) {
      if (!std::isfinite(row[i]))
        throw NonFiniteError("non-finite value in storage column \"" + table.labels[i] + "\" row " + std::to_string(r));
      std::snprintf(buf, sizeof buf, "%.17g", row[i]);
      if (i) out += '\t';
      out += buf;
    }
    out += "\n";
  }
  return out;
}

double interpolate_storage_column(const StorageTable& table, size_t column, double t) {
  const auto& rows = table.rows;
  if (t <= rows.front()[0]) return rows.front()[column];
  if (t >= rows.back()[0]) return rows.back()[column];
  const auto hi = std::upper_bound(rows.begin(), rows.end(), t,
                                   [](double x, const std::vector<double>& r) { return x < r[0]; });
  const auto lo = hi - 1;
  const double s = (t - (*lo)[0]) / ((*hi)[0] - (*lo)[0]);
  return (*lo)[column] + s * ((*hi)[column] - (*lo)[column]);
}

}  // namespace eyesim
