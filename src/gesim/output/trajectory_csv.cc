#include "gesim/output/trajectory_csv.h"

#include <charconv>
#include <cstddef>
#include <set>
#include <system_error>

#include "gesim/core/atomic_file.h"
#include "gesim/core/error.h"

namespace gesim::output {

namespace {

// A name needs quotes when it holds a separator, a quote or a line break (RFC 4180).
void AppendName(std::string& out, const std::string& name) {
  if (name.find_first_of(",\"\r\n") == std::string::npos) {
    out += name;
    return;
  }
  out += '"';
  for (char c : name) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

void AppendNumber(std::string& out, double value) {
  char buffer[kMaxCsvNumberChars];
  out.append(buffer, AppendCsvNumber(buffer, value));
}

std::string Where(const std::string& file, int line) {
  return file + ":" + std::to_string(line) + ": ";
}

// Splits the header line into names, honouring quotes.
std::vector<std::string> SplitHeader(std::string_view line, const std::string& file) {
  std::vector<std::string> names;
  std::string current;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        current += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        current += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      names.push_back(std::move(current));
      current.clear();
    } else {
      current += c;
    }
  }
  if (quoted) {
    throw InputError(Where(file, 1) + "unterminated quote in the header; close it with '\"'");
  }
  names.push_back(std::move(current));
  return names;
}

}  // namespace

char* AppendCsvNumber(char* out, double value) {
  // Without a format, to_chars writes the shortest text from_chars reads back to `value`.
  return std::to_chars(out, out + kMaxCsvNumberChars, value).ptr;
}

std::string CsvHeaderLine(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t c = 0; c < names.size(); ++c) {
    if (c > 0) out += ',';
    AppendName(out, names[c]);
  }
  out += '\n';
  return out;
}

std::string FormatCsv(const std::vector<std::string>& names, std::span<const double> values) {
  const std::size_t cols = names.size();
  const std::size_t rows = cols == 0 ? 0 : values.size() / cols;
  std::string out = CsvHeaderLine(names);
  out.reserve(out.size() + rows * cols * 20);
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < cols; ++c) {
      if (c > 0) out += ',';
      AppendNumber(out, values[r * cols + c]);
    }
    out += '\n';
  }
  return out;
}

void WriteTrajectoryCsv(const TrajectoryTable& table, const std::string& path) {
  const std::size_t cols = table.names.size();
  const std::size_t rows = table.rows();
  std::vector<double> values(rows * cols);
  for (std::size_t c = 0; c < cols; ++c) {
    for (std::size_t r = 0; r < rows; ++r) values[r * cols + c] = table.columns[c][r];
  }
  WriteFileAtomically(path, FormatCsv(table.names, values));
}

TrajectoryTable ParseTrajectoryCsv(std::string_view text, const std::string& file) {
  TrajectoryTable table;
  std::size_t pos = 0;
  int line_number = 0;
  auto next_line = [&](std::string_view& line) {
    if (pos >= text.size()) return false;
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    line = text.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = end + 1;
    ++line_number;
    return true;
  };

  std::string_view line;
  if (!next_line(line) || line.empty()) {
    throw InputError(Where(file, 1) +
                     "empty file: expected a header line 't,q:NAME,...'; is this a trajectory.csv "
                     "a run wrote?");
  }
  table.names = SplitHeader(line, file);
  if (table.names.front() != "t") {
    throw InputError(Where(file, 1) + "the first column is '" + table.names.front() +
                     "', expected 't'; is this a trajectory.csv a run wrote?");
  }
  std::set<std::string> seen;
  for (std::size_t c = 0; c < table.names.size(); ++c) {
    if (table.names[c].empty()) {
      throw InputError(Where(file, 1) + "column " + std::to_string(c + 1) + " has no name");
    }
    if (!seen.insert(table.names[c]).second) {
      throw InputError(Where(file, 1) + "column '" + table.names[c] +
                       "' appears twice; every column needs a distinct name");
    }
  }
  const std::size_t cols = table.names.size();
  table.columns.assign(cols, {});

  while (next_line(line)) {
    if (line.empty()) {
      if (pos >= text.size()) break;  // the final line break
      throw InputError(Where(file, line_number) + "empty line; expected " + std::to_string(cols) +
                       " numbers");
    }
    std::size_t field = 0;
    std::size_t start = 0;
    while (true) {
      std::size_t end = line.find(',', start);
      const bool last = end == std::string_view::npos;
      if (last) end = line.size();
      if (field >= cols) {
        throw InputError(Where(file, line_number) + "more than the header's " +
                         std::to_string(cols) + " fields");
      }
      const std::string_view cell = line.substr(start, end - start);
      double value = 0.0;
      const auto result = std::from_chars(cell.data(), cell.data() + cell.size(), value);
      if (cell.empty() || result.ec != std::errc() || result.ptr != cell.data() + cell.size()) {
        throw InputError(Where(file, line_number) + "field " + std::to_string(field + 1) + " ('" +
                         table.names[field] + "') is '" + std::string(cell) + "', not a number");
      }
      table.columns[field].push_back(value);
      ++field;
      if (last) break;
      start = end + 1;
    }
    if (field != cols) {
      throw InputError(Where(file, line_number) + std::to_string(field) + " fields, expected " +
                       std::to_string(cols) + " as in the header; the file may be truncated");
    }
  }
  return table;
}

TrajectoryTable ReadTrajectoryCsv(const std::string& path) {
  return ParseTrajectoryCsv(ReadFile(path), path);
}

}  // namespace gesim::output
