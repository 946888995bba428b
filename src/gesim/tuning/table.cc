#include "gesim/tuning/table.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/core/number_text.h"
#include "gesim/core/text.h"

namespace gesim::tuning {

namespace {

std::string MarkdownCell(const std::string& cell) {
  std::string out;
  for (char c : cell) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

nlohmann::ordered_json JsonCell(const std::string& cell) {
  if (cell.empty()) return nullptr;
  const double value = ParseNumber(cell).value_or(std::nan(""));
  if (std::isfinite(value) && cell.find_first_not_of("+-0123456789.eE") == std::string::npos) {
    if (value == std::floor(value) && std::abs(value) < 1e15 &&
        cell.find_first_of(".eE") == std::string::npos) {
      return static_cast<long long>(value);
    }
    return value;
  }
  return cell;
}

}  // namespace

TableFormat ParseTableFormat(const std::string& text, const std::string& what) {
  if (text == "md" || text == "markdown") return TableFormat::kMarkdown;
  if (text == "csv") return TableFormat::kCsv;
  if (text == "json") return TableFormat::kJson;
  throw ArgumentError(what + " must be md, csv or json, not '" + text + "'");
}

std::string FormatTables(const std::vector<Table>& tables, TableFormat format) {
  std::string out;
  if (format == TableFormat::kJson) {
    nlohmann::ordered_json all = nlohmann::ordered_json::object();
    for (const auto& t : tables) {
      nlohmann::ordered_json rows = nlohmann::ordered_json::array();
      for (const auto& row : t.rows) {
        nlohmann::ordered_json r = nlohmann::ordered_json::object();
        for (std::size_t c = 0; c < t.columns.size() && c < row.size(); ++c) {
          r[t.columns[c]] = JsonCell(row[c]);
        }
        rows.push_back(std::move(r));
      }
      all[t.name] = {
          {"title", t.title}, {"columns", t.columns}, {"rows", rows}, {"notes", t.notes}};
    }
    return all.dump(2) + "\n";
  }
  if (format == TableFormat::kCsv) {
    for (const auto& t : tables) {
      out += "table";
      for (const auto& c : t.columns) out += "," + CsvField(c);
      out += "\n";
      for (const auto& row : t.rows) {
        out += CsvField(t.name);
        for (const auto& cell : row) out += "," + CsvField(cell);
        out += "\n";
      }
    }
    return out;
  }
  for (std::size_t k = 0; k < tables.size(); ++k) {
    const Table& t = tables[k];
    if (k > 0) out += "\n";
    out += "### " + t.title + "\n\n";
    out += t.rows.empty() ? std::string("(no data)\n") : FormatMarkdownTable(t);
    for (const auto& note : t.notes) out += "\n" + note + "\n";
  }
  return out;
}

std::string FormatMarkdownTable(const Table& t) {
  std::string out = "|";
  for (const auto& c : t.columns) out += " " + MarkdownCell(c) + " |";
  out += "\n|";
  for (std::size_t c = 0; c < t.columns.size(); ++c) {
    out += c < t.align.size() && t.align[c] == ColumnAlign::kRight ? "---:|" : "---|";
  }
  out += "\n";
  for (const auto& row : t.rows) {
    out += "|";
    for (const auto& cell : row) out += " " + MarkdownCell(cell) + " |";
    out += "\n";
  }
  return out;
}

std::string FormatSeconds(double seconds) {
  if (!std::isfinite(seconds)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", seconds);
  return buf;
}

std::string FormatPercent(double percent) {
  if (!std::isfinite(percent)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", percent);
  return buf;
}

}  // namespace gesim::tuning
