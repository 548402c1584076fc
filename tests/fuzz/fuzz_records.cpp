// A batch input (JSON Lines or CSV, the first byte chooses) parsed into records: never throws
// but for a bad CSV header (RunInputError); one record per non-blank line, in line order, each
// either a valid record with slices or an error text.
#include <cstdlib>
#include <string>

#include "apps/analyses/batch/batch.hpp"
#include "tests/fuzz/fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  using namespace cuspidal::batch;
  const Format format = data[0] % 3 == 0 ? Format::Csv : data[0] % 3 == 1 ? Format::JsonLines : Format::Auto;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  Input in;
  try {
    in = parse_input(text, format, "fuzz");
  } catch (const RunInputError&) {
    return 0;
  }
  long last = 0;
  for (const Record& r : in.records) {
    if (r.line <= last) std::abort();
    last = r.line;
    if (r.ok() == !r.error.empty()) std::abort();
    if (r.ok() && (r.slices.empty() || !r.geometry)) std::abort();
    if (!valid_utf8(error_line(r.line, r.id_json, nullptr, r.error))) std::abort();
  }
  return 0;
}
