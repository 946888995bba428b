#include "gesim/output/study_table.h"

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "gesim/core/atomic_file.h"
#include "gesim/core/error.h"
#include "gesim/output/trajectory_csv.h"

namespace gesim::output {

namespace {

// The columns before the quantities and between them and the outputs.
constexpr const char* kFixedAfter[] = {"status", "group",  "time",        "step",
                                       "kind",   "reason", "max_residual"};
constexpr std::size_t kFixedCount = sizeof(kFixedAfter) / sizeof(kFixedAfter[0]);
constexpr const char* kSuffixes[] = {":min", ":max", ":final"};

std::string Text(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string Number(double v) {
  if (!std::isfinite(v)) return "";
  char buffer[kMaxCsvNumberChars];
  return std::string(buffer, AppendCsvNumber(buffer, v));
}

// One CSV record from `text` at `pos` (quoted fields may hold line breaks); false at the end.
bool NextRecord(std::string_view text, std::size_t& pos, std::vector<std::string>& fields) {
  fields.clear();
  if (pos >= text.size()) return false;
  std::string field;
  bool quoted = false;
  while (pos < text.size()) {
    const char c = text[pos++];
    if (quoted) {
      if (c == '"') {
        if (pos < text.size() && text[pos] == '"') {
          field += '"';
          ++pos;
        } else {
          quoted = false;
        }
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(std::move(field));
      field.clear();
    } else if (c == '\n') {
      break;
    } else if (c != '\r') {
      field += c;
    }
  }
  fields.push_back(std::move(field));
  return true;
}

class Parser {
 public:
  Parser(const std::string& file, int line) : file_(file), line_(line) {}

  double Number(const std::string& text, const std::string& column) const {
    if (text.empty()) return kNotAvailable;
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (end != text.c_str() + text.size() || errno == ERANGE) {
      Fail("column " + column + ": '" + text + "' is not a number");
    }
    return v;
  }

  [[noreturn]] void Fail(const std::string& what) const {
    throw InputError(file_ + ":" + std::to_string(line_) + ": not a study table: " + what +
                     "; write it again with 'gesim sweep'");
  }

 private:
  const std::string& file_;
  int line_;
};

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

std::string FormatStudyCsv(const StudyTable& table) {
  std::string out = "variant";
  for (const auto& q : table.quantities) out += "," + Text(q);
  for (const char* c : kFixedAfter) out += std::string(",") + c;
  for (const auto& o : table.outputs) {
    for (const char* s : kSuffixes) out += "," + Text(o + s);
  }
  out += "\n";
  for (const StudyRow& r : table.rows) {
    out += std::to_string(r.variant);
    for (std::size_t i = 0; i < table.quantities.size(); ++i) {
      out += "," + Number(i < r.values.size() ? r.values[i] : kNotAvailable);
    }
    out += r.assembled ? ",assembled" : ",failed";
    out += "," + Text(r.group) + "," + Number(r.time) + "," +
           (r.step >= 0 ? std::to_string(r.step) : std::string()) + "," + Text(r.kind) + "," +
           Text(r.reason) + "," + Number(r.max_residual);
    for (std::size_t i = 0; i < table.outputs.size(); ++i) {
      const OutputExtremes e = i < r.outputs.size() ? r.outputs[i] : OutputExtremes{};
      out += "," + Number(e.min) + "," + Number(e.max) + "," + Number(e.final);
    }
    out += "\n";
  }
  return out;
}

StudyTable ParseStudyCsv(std::string_view text, const std::string& file) {
  StudyTable table;
  std::size_t pos = 0;
  std::vector<std::string> fields;
  int line = 1;
  if (!NextRecord(text, pos, fields) || fields.empty() || fields[0] != "variant") {
    Parser(file, line).Fail("the first column must be 'variant'");
  }
  std::size_t status = 1;
  while (status < fields.size() && fields[status] != "status") ++status;
  if (status + kFixedCount > fields.size()) Parser(file, line).Fail("no status column");
  for (std::size_t i = 0; i < kFixedCount; ++i) {
    if (fields[status + i] != kFixedAfter[i]) {
      Parser(file, line)
          .Fail(std::string("expected column '") + kFixedAfter[i] + "', found '" +
                fields[status + i] + "'");
    }
  }
  table.quantities.assign(fields.begin() + 1, fields.begin() + static_cast<long>(status));
  const std::size_t first_output = status + kFixedCount;
  if ((fields.size() - first_output) % 3 != 0) {
    Parser(file, line).Fail("the output columns do not come in threes (min, max, final)");
  }
  for (std::size_t i = first_output; i < fields.size(); i += 3) {
    if (!EndsWith(fields[i], ":min")) Parser(file, line).Fail("'" + fields[i] + "' is not :min");
    table.outputs.push_back(fields[i].substr(0, fields[i].size() - 4));
  }
  const std::size_t columns = fields.size();
  const std::vector<std::string> header = fields;
  while (true) {
    const std::size_t before = pos;
    if (!NextRecord(text, pos, fields)) break;
    ++line;  // the record's first line
    const int record_line = line;
    for (std::size_t i = before; i + 1 < pos; ++i) line += text[i] == '\n' ? 1 : 0;
    if (fields.size() == 1 && fields[0].empty()) continue;  // a blank last line
    const Parser p(file, record_line);
    if (fields.size() != columns) {
      p.Fail(std::to_string(fields.size()) + " fields, the header has " + std::to_string(columns));
    }
    StudyRow r;
    const double variant = p.Number(fields[0], "variant");
    // Checked before the conversions: a double outside int's range converts to undefined
    // behaviour.
    if (!(variant >= 0 && variant <= INT_MAX) || variant != std::floor(variant)) {
      p.Fail("bad variant number '" + fields[0] + "'");
    }
    r.variant = static_cast<int>(variant);
    for (std::size_t i = 1; i < status; ++i) r.values.push_back(p.Number(fields[i], header[i]));
    if (fields[status] != "assembled" && fields[status] != "failed") {
      p.Fail("status '" + fields[status] + "' is neither assembled nor failed");
    }
    r.assembled = fields[status] == "assembled";
    r.group = fields[status + 1];
    r.time = p.Number(fields[status + 2], "time");
    const double step = p.Number(fields[status + 3], "step");
    if (!fields[status + 3].empty() &&
        (!(step >= -1 && step <= INT_MAX) || step != std::floor(step))) {
      p.Fail("bad step number '" + fields[status + 3] + "'");
    }
    r.step = fields[status + 3].empty() ? -1 : static_cast<int>(step);
    r.kind = fields[status + 4];
    r.reason = fields[status + 5];
    r.max_residual = p.Number(fields[status + 6], "max_residual");
    bool any = false;
    std::vector<OutputExtremes> outputs;
    for (std::size_t i = first_output; i < columns; i += 3) {
      OutputExtremes e{p.Number(fields[i], header[i]), p.Number(fields[i + 1], header[i + 1]),
                       p.Number(fields[i + 2], header[i + 2])};
      any = any || std::isfinite(e.min) || std::isfinite(e.max) || std::isfinite(e.final);
      outputs.push_back(e);
    }
    if (any) r.outputs = std::move(outputs);
    table.rows.push_back(std::move(r));
  }
  return table;
}

StudyTable ReadStudyCsv(const std::string& path) { return ParseStudyCsv(ReadFile(path), path); }

}  // namespace gesim::output
