#include "apps/analyses/batch/csv_output.hpp"

#include <cctype>
#include <vector>

#include "apps/analyses/batch/batch.hpp"
#include "apps/edges/io/json.hpp"

namespace cuspidal {
namespace batch {

const char* const kCsvOutputHeader =
    "id,line,a2,a3x,a3y,d1,d2,d3,L1,count,certified,error,timeout,cusps_L2_L3,time_ms,json";
const char* const kCsvOutputHeaderLimits =
    "id,line,a2,a3x,a3y,d1,d2,d3,L1,count,count_within_limits,certified,error,timeout,cusps_L2_L3,time_ms,json";

std::string csv_output_header(const CsvColumns& columns) {
  return std::string("id,line,a2,a3x,a3y,d1,d2,d3,L1,count,") + (columns.limits ? "count_within_limits," : "") +
         (columns.design ? "max_count,interval_count," : "") + "certified,error,timeout,cusps_L2_L3,time_ms,json";
}

std::optional<CsvColumns> csv_output_header_columns(const std::string& row) {
  for (const bool limits : {false, true})
    for (const bool design : {false, true})
      if (row == csv_output_header(CsvColumns{limits, design})) return CsvColumns{limits, design};
  return std::nullopt;
}

bool is_csv_output_header(const std::string& row) { return csv_output_header_columns(row).has_value(); }

namespace {

// A key named in the line's text and present at its top level (the text test first: cheap).
bool has_top_level_key(const std::string& json_line, const char* key) {
  if (json_line.find(std::string("\"") + key + "\"") == std::string::npos) return false;
  try {
    const json::Value v = json::parse(json_line);
    return v.type == json::Value::Object && v.find(key);
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

bool has_count_within_limits(const std::string& json_line) { return has_top_level_key(json_line, "count_within_limits"); }

bool is_design_line(const std::string& json_line) { return has_top_level_key(json_line, "design"); }

CsvColumns columns_of_line(const std::string& json_line) {
  return CsvColumns{has_count_within_limits(json_line), is_design_line(json_line)};
}

bool is_csv_output(const std::string& path) {
  if (path.size() < 4) return false;
  std::string ext = path.substr(path.size() - 4);
  for (auto& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".csv";
}

namespace {

std::string cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// A scalar JSON value as cell text: strings unquoted (line breaks as spaces, so that every row
// is one line of the file; the JSON column keeps the exact text), numbers and booleans as written.
std::string scalar(const json::Value* v) {
  if (!v) return "";
  switch (v->type) {
    case json::Value::String: {
      std::string t = v->text;
      for (auto& c : t)
        if (c == '\n' || c == '\r') c = ' ';
      return t;
    }
    case json::Value::Number: return v->text;
    case json::Value::Bool: return v->boolean ? "true" : "false";
    default: return "";
  }
}

}  // namespace

std::string csv_output_row(const std::string& json_line, const CsvColumns& columns) {
  json::Value v;
  try {
    v = json::parse(json_line);
  } catch (const std::exception&) {
    // Kept whole: never lost.
    return std::string(15 + columns.limits + 2 * columns.design, ',') + cell(json_line);
  }
  const bool design = v.type == json::Value::Object && v.find("design");
  std::vector<std::string> c;
  c.push_back(scalar(v.find("id")));
  c.push_back(scalar(v.find("line")));
  const json::Value* g = v.find("geometry");
  for (const char* k : {"a2", "a3x", "a3y", "d1", "d2", "d3"}) c.push_back(g ? scalar(g->find(k)) : "");
  c.push_back(scalar(v.find("L1")));
  c.push_back(scalar(v.find("count")));
  if (columns.limits) c.push_back(scalar(v.find("count_within_limits")));
  if (columns.design) {
    c.push_back(scalar(v.find("max_count")));
    c.push_back(scalar(v.find("interval_count")));
  }
  c.push_back(scalar(v.find("certified")));
  c.push_back(scalar(v.find("error")));
  // A design line stopped by the time limit is its record's timeout (certified false).
  c.push_back(design && !v.find("timeout") ? scalar(v.find("stopped_by_time")) : scalar(v.find("timeout")));
  std::string pts;
  if (const json::Value* cusps = v.find("cusps"))
    for (const auto& p : cusps->array) pts += (pts.empty() ? "" : ";") + scalar(p.find("L2")) + " " + scalar(p.find("L3"));
  c.push_back(pts);
  c.push_back(scalar(v.find("time_ms")));
  c.push_back(json_line);
  std::string row;
  for (size_t i = 0; i < c.size(); ++i) row += (i ? "," : "") + cell(c[i]);
  return row;
}

std::optional<std::string> json_line_of_csv_row(const std::string& row) {
  if (is_csv_output_header(row)) return std::nullopt;
  try {
    const std::vector<std::string> cells = split_csv_line(row);
    if (cells.size() < 16 || cells.size() > 19 || cells.back().empty() || cells.back()[0] != '{')
      return std::nullopt;
    return cells.back();
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace batch
}  // namespace cuspidal
