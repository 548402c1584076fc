// The CSV form of a batch output (an output file whose name ends in .csv, for batch and merge):
// a header row, then one row per output line with its main fields as columns for a
// spreadsheet, and the whole JSON line in the last column, so that the way back is exact
// (resume and merge read a CSV output through it, and the JSON Lines machinery does the rest).
#pragma once
#include <optional>
#include <string>

namespace cuspidal {
namespace batch {

// The header (without the newline); the second form, with a count_within_limits column after
// count, is that of an output where some record has joint limits (docs/batch.md). Readers take
// both.
extern const char* const kCsvOutputHeader;
extern const char* const kCsvOutputHeaderLimits;
bool is_csv_output_header(const std::string& row);

// Whether an output path names the CSV form (".csv", any case).
bool is_csv_output(const std::string& path);
// The row of one output line (without the newline); limits_column: the header's second form.
std::string csv_output_row(const std::string& json_line, bool limits_column = false);
// The JSON line a row carries; nullopt for a header or a row that is not one of ours.
std::optional<std::string> json_line_of_csv_row(const std::string& row);
// Whether an output line carries count_within_limits (a result judged against joint limits).
bool has_count_within_limits(const std::string& json_line);

}  // namespace batch
}  // namespace cuspidal
