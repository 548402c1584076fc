// The CSV form of a batch output (an output file whose name ends in .csv, for batch and merge):
// a header row, then one row per output line with its main fields as columns for a
// spreadsheet, and the whole JSON line in the last column, so that the way back is exact
// (resume and merge read a CSV output through it, and the JSON Lines machinery does the rest).
#pragma once
#include <optional>
#include <string>

namespace cuspidal {
namespace batch {

// The optional columns of the header (docs/batch.md, "CSV output"): count_within_limits after
// count when some record has joint limits; max_count and intervals after it when some record
// is a design record ("L1": "all"). Readers take every form.
struct CsvColumns {
  bool limits = false;
  bool design = false;
  bool operator==(const CsvColumns& o) const { return limits == o.limits && design == o.design; }
  bool operator!=(const CsvColumns& o) const { return !(*this == o); }
  // Each column either of them has.
  CsvColumns with(const CsvColumns& o) const { return CsvColumns{limits || o.limits, design || o.design}; }
};

// The header (without the newline). The first two are the forms without design columns.
extern const char* const kCsvOutputHeader;
extern const char* const kCsvOutputHeaderLimits;
std::string csv_output_header(const CsvColumns& columns);
// The columns of a header row; nullopt when the row is no header of ours.
std::optional<CsvColumns> csv_output_header_columns(const std::string& row);
bool is_csv_output_header(const std::string& row);

// Whether an output path names the CSV form (".csv", any case).
bool is_csv_output(const std::string& path);
// The row of one output line (without the newline), under the header of `columns`.
std::string csv_output_row(const std::string& json_line, const CsvColumns& columns);
inline std::string csv_output_row(const std::string& json_line, bool limits_column = false) {
  return csv_output_row(json_line, CsvColumns{limits_column, false});
}
// The JSON line a row carries; nullopt for a header or a row that is not one of ours.
std::optional<std::string> json_line_of_csv_row(const std::string& row);
// Whether an output line carries count_within_limits (a result judged against joint limits).
bool has_count_within_limits(const std::string& json_line);
// Whether an output line is a design record's (it carries the classification, key "design").
bool is_design_line(const std::string& json_line);
// The columns an output line needs.
CsvColumns columns_of_line(const std::string& json_line);

}  // namespace batch
}  // namespace cuspidal
