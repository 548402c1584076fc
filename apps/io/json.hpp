// A small JSON value with a strict parser and a writer: enough for geometry files, batch
// records and the command's output. Numbers keep their source text so that "15.91" in a
// file is read exactly as written (never through a double).
#pragma once
#include <map>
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

Value parse(const std::string& text);

std::string quote(const std::string& s);

// Streaming writer with pretty or compact layout.
class Writer {
 public:
  explicit Writer(bool pretty = true) : pretty_(pretty) {}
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
  Writer& number(double v, int decimals = 3);
  Writer& raw(const std::string& r);
  const std::string& str() const { return out_; }

 private:
  void separator();
  void newline();
  bool pretty_;
  std::string out_;
  std::vector<bool> first_;
  bool after_key_ = false;
};

}  // namespace json
}  // namespace cuspidal
