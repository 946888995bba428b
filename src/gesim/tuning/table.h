// A report table as plain text cells, and its three renderings: a markdown table (for reading),
// CSV (for spreadsheets) and JSON (for programs). `gesim report` and `gesim bench tuning` print
// them.
#ifndef GESIM_TUNING_TABLE_H_
#define GESIM_TUNING_TABLE_H_

#include <string>
#include <vector>

namespace gesim::tuning {

// How markdown aligns a column: "---" (left) or "---:" (right, for numbers).
enum class ColumnAlign { kLeft, kRight };

struct Table {
  std::string name;   // "table2": the JSON key and the CSV first column
  std::string title;  // "Table 2: best backend per size and sparsity"
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;  // one cell per column
  std::vector<std::string> notes;              // printed under the table
  std::vector<ColumnAlign> align = {};         // per column; missing ones are left-aligned
};

enum class TableFormat { kMarkdown, kCsv, kJson };

// "md", "csv" or "json"; throws ArgumentError naming `what` otherwise (each application names
// its own input: the CLI "--format").
TableFormat ParseTableFormat(const std::string& text, const std::string& what = "the table format");

// Markdown: "### title", the table, the notes. CSV: one header line "table,COLUMNS..." per table
// then its rows (cells quoted as CsvField does); notes are left out. JSON: an
// object {NAME: {title, columns, rows: [{COLUMN: cell}], notes}}; a cell that is a number in
// full is written as a number, "" as null.
std::string FormatTables(const std::vector<Table>& tables, TableFormat format);

// The markdown table alone, for callers that write their own headings: the header line, the
// rule (by `align`) and one line per row, "| cell | cell |", pipes in cells escaped.
std::string FormatMarkdownTable(const Table& table);

// Numbers as the tables print them: "%.4g" seconds, "%.1f" percentages.
std::string FormatSeconds(double seconds);
std::string FormatPercent(double percent);

}  // namespace gesim::tuning

#endif  // GESIM_TUNING_TABLE_H_
