// A line of a batch output, as resume and merge read it back: parsed or refused, never a crash;
// a parsed line keeps its key.
#include <cstdlib>
#include <string>

#include "apps/analyses/batch/batch.hpp"
#include "apps/analyses/batch/csv_output.hpp"
#include "tests/fuzz/fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  using namespace cuspidal::batch;
  if (const auto o = parse_output_line(text)) {
    if (o->key.line < 1) std::abort();
  }
  (void)json_line_of_csv_row(text);
  return 0;
}
