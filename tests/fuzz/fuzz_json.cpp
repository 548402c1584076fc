// json::parse on arbitrary bytes: a Value or a ParseError; a parsed document written back by the
// Writer parses again to the same structure.
#include <cstdlib>
#include <string>

#include "apps/edges/io/json.hpp"
#include "tests/fuzz/fuzz_targets.hpp"

namespace {

using cuspidal::json::Value;

void write(cuspidal::json::Writer& w, const Value& v) {
  switch (v.type) {
    case Value::Null: w.raw("null"); break;
    case Value::Bool: w.value(v.boolean); break;
    case Value::Number: w.raw(v.text); break;
    case Value::String: w.value(v.text); break;
    case Value::Array:
      w.begin_array();
      for (const auto& x : v.array) write(w, x);
      w.end_array();
      break;
    case Value::Object:
      w.begin_object();
      for (const auto& [k, x] : v.object) {
        w.key(k);
        write(w, x);
      }
      w.end_object();
      break;
  }
}

bool same(const Value& a, const Value& b) {
  if (a.type != b.type || a.boolean != b.boolean || a.text != b.text) return false;
  if (a.array.size() != b.array.size() || a.object.size() != b.object.size()) return false;
  for (size_t i = 0; i < a.array.size(); ++i)
    if (!same(a.array[i], b.array[i])) return false;
  for (size_t i = 0; i < a.object.size(); ++i)
    if (a.object[i].first != b.object[i].first || !same(a.object[i].second, b.object[i].second)) return false;
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  Value v;
  try {
    v = cuspidal::json::parse(text);
  } catch (const cuspidal::json::ParseError&) {
    return 0;
  }
  cuspidal::json::Writer w(false);
  write(w, v);
  Value again;
  try {
    again = cuspidal::json::parse(w.str());
  } catch (const cuspidal::json::ParseError&) {
    std::abort();  // the writer wrote what the parser refuses
  }
  if (!same(v, again)) std::abort();
  return 0;
}
