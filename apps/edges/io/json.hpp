// A small JSON value and a writer, both on nlohmann-json: enough for geometry files, batch
// records and the command's output. Numbers keep their source text so that "15.91" in a
// file is read exactly as written (never through a double).
#pragma once
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace cuspidal {
namespace json {

struct Value {
  enum Type { Null, Bool, Number, String, Array, Object } type = Null;
  bool boolean = false;
  std::string text;  // number source text or string contents
  std::vector<Value> array;
  std::vector<std::pair<std::string, Value>> object;  // insertion order kept

  const Value* find(const std::string& key) const;
};

class ParseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Strict RFC 8259 (one value, no trailing text); an object with a key twice is rejected
// naming the key. Numbers beyond a double's range (1e400) are rejected by nlohmann's lexer.
Value parse(const std::string& text);

// s as a JSON string literal.
std::string quote(const std::string& s);

// Builds one JSON document, pretty (2-space indent) or compact, keys in insertion order.
class Writer {
 public:
  explicit Writer(bool pretty = true);
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  Writer& begin_object();
  Writer& end_object();
  Writer& begin_array();
  Writer& end_array();
  Writer& key(const std::string& k);
  Writer& value(const std::string& s);
  Writer& value(const char* s) { return value(std::string(s)); }
  Writer& value(bool b);
  Writer& value(long v);
  Writer& value(int v) { return value(long(v)); }
  // v with exactly `decimals` digits after the point, as printf's %.*f.
  Writer& number(double v, int decimals = 3);
  // A JSON value given as its text, written verbatim: exact numbers (a batch id such as 1.50
  // or 10^30 is echoed as given), numbers at a chosen precision.
  Writer& raw(const std::string& r);
  std::string str() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace json
}  // namespace cuspidal
