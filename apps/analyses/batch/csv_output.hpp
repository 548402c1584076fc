// The CSV form of a batch output (an output file whose name ends in .csv, for batch and merge):
// a header row, then one row per output line with its main fields as columns for a
// spreadsheet, and the whole JSON line in the last column, so that the way back is exact
// (resume and merge read a CSV output through it, and the JSON Lines machinery does the rest).
#pragma once
#include <optional>
#include <string>

namespace cuspidal {
namespace batch {

extern const char* const kCsvOutputHeader;  // without the newline

// Whether an output path names the CSV form (".csv", any case).
bool is_csv_output(const std::string& path);
// The row of one output line (without the newline).
std::string csv_output_row(const std::string& json_line);
// The JSON line a row carries; nullopt for the header or a row that is not one of ours.
std::optional<std::string> json_line_of_csv_row(const std::string& row);

}  // namespace batch
}  // namespace cuspidal
