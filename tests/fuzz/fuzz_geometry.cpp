// Geometry specs from arbitrary text: six comma-separated numbers (the command line's form) or a
// JSON object (a geometry file's content); a Geometry or an InputError. Never a file name: text
// without a comma that is no preset is skipped.
#include <cstdlib>
#include <string>

#include "apps/edges/io/geometry_input.hpp"
#include "apps/edges/io/json.hpp"
#include "tests/fuzz/fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    if (!text.empty() && text[0] == '{') {
      const cuspidal::Geometry g =
          cuspidal::Geometry::from_strings(cuspidal::geometry_from_json(cuspidal::json::parse(text), "fuzz"));
      (void)g;
    } else if (text.find(',') != std::string::npos || cuspidal::preset_json(text)) {
      (void)cuspidal::resolve_geometry(text, "fuzz");
    }
  } catch (const cuspidal::InputError&) {
  } catch (const cuspidal::json::ParseError&) {
  }
  return 0;
}
