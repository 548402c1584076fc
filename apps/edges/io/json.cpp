#include "apps/edges/io/json.hpp"

#include <cmath>
#include <cstdio>
#include <set>

#include <nlohmann/json.hpp>

#include "algebra/exact_number.hpp"

namespace cuspidal {
namespace json {

const Value* Value::find(const std::string& key) const {
  if (type != Object) return nullptr;
  for (const auto& [k, v] : object)
    if (k == key) return &v;
  return nullptr;
}

namespace {

using nlohmann::ordered_json;

// nlohmann's exception texts start with "[json.exception.parse_error.101] parse error at line
// 1, column 7: "; the byte offset we report says where, so keep only the reason.
std::string reason(const std::string& what) {
  std::string s = what;
  if (s.rfind("[json.exception.", 0) == 0 && s.find("] ") != std::string::npos) s = s.substr(s.find("] ") + 2);
  const size_t colon = s.find(": ");
  if (s.rfind("parse error", 0) == 0 && colon != std::string::npos) s = s.substr(colon + 2);
  if (s.find("surrogate") != std::string::npos) s += " (a lone surrogate is not UTF-8)";
  return s;
}

// Builds a Value from nlohmann's SAX events. Number events carry the token's text for
// floats (and integers beyond 64 bits, which the lexer hands over as floats); a 64-bit
// integer's decimal text is the token itself (JSON has no leading zeros or '+').
class Builder : public nlohmann::json_sax<nlohmann::json> {
 public:
  Value root;

  bool null() override { return place(Value{}); }
  bool boolean(bool b) override {
    Value v;
    v.type = Value::Bool;
    v.boolean = b;
    return place(std::move(v));
  }
  bool number_integer(number_integer_t n) override { return number(std::to_string(n)); }
  bool number_unsigned(number_unsigned_t n) override { return number(std::to_string(n)); }
  bool number_float(number_float_t, const string_t& text) override { return number(text); }
  bool string(string_t& s) override {
    Value v;
    v.type = Value::String;
    v.text = std::move(s);
    return place(std::move(v));
  }
  bool binary(binary_t&) override { return false; }  // not produced by the JSON lexer
  bool start_object(std::size_t) override {
    Value v;
    v.type = Value::Object;
    return open(std::move(v));
  }
  bool key(string_t& k) override {
    if (!frames_.back().keys.insert(k).second) throw ParseError("invalid JSON: duplicate key \"" + shown(k) + "\"");
    frames_.back().last_key = k;
    key_ = std::move(k);
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override {
    Value v;
    v.type = Value::Array;
    return open(std::move(v));
  }
  bool end_array() override { return close(); }
  bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& ex) override {
    // position counts the byte that failed; report the offset of the last good one as before.
    std::string where = "invalid JSON at byte " + std::to_string(position > 0 ? position - 1 : 0);
    if (!frames_.empty() && !frames_.back().last_key.empty()) where += " near \"" + shown(frames_.back().last_key) + "\"";
    throw ParseError(where + ": " + shown(reason(ex.what()), 200));
  }

 private:
  struct Frame {
    Value* value;
    std::set<std::string> keys;  // Object: the keys seen so far
    std::string last_key;        // names the place of a syntax error
  };
  std::vector<Frame> frames_;
  std::string key_;  // the key of the next member of the innermost object

  bool number(std::string text) {
    Value v;
    v.type = Value::Number;
    v.text = std::move(text);
    return place(std::move(v));
  }
  // Pointers into the parents' vectors stay valid: a parent does not grow while a child is open.
  Value* place(Value v) {
    if (frames_.empty()) {
      root = std::move(v);
      return &root;
    }
    Value& parent = *frames_.back().value;
    if (parent.type == Value::Array) {
      parent.array.push_back(std::move(v));
      return &parent.array.back();
    }
    parent.object.emplace_back(std::move(key_), std::move(v));
    key_.clear();
    return &parent.object.back().second;
  }
  bool open(Value v) {
    // A deeper document is no geometry or record; the limit also bounds Value's recursion.
    if (frames_.size() >= 64) throw ParseError("invalid JSON: nesting too deep");
    frames_.push_back(Frame{place(std::move(v)), {}, {}});
    return true;
  }
  bool close() {
    frames_.pop_back();
    key_.clear();
    return true;
  }
};

std::string dump(const ordered_json& j, bool pretty) {
  return j.dump(pretty ? 2 : -1, ' ', false, ordered_json::error_handler_t::replace);
}

}  // namespace

Value parse(const std::string& text) {
  Builder b;
  nlohmann::json::sax_parse(text, &b, nlohmann::json::input_format_t::json, true);
  return std::move(b.root);
}

std::string quote(const std::string& s) { return dump(ordered_json(s), false); }

// nlohmann holds numbers as int64, uint64 or double, which cannot keep an exact text such as
// "1.50" or 10^30. Writer never stores a JSON null of its own, so each raw text is held as a
// null in the tree and spliced into the dump in document order.
struct Writer::Impl {
  bool pretty;
  ordered_json root;
  std::vector<ordered_json*> open;  // the arrays and objects not yet ended, innermost last
  std::string key;
  std::vector<std::string> raws;

  void place(ordered_json v) {
    if (open.empty()) {
      root = std::move(v);
      if (root.is_structured()) open.push_back(&root);
      return;
    }
    ordered_json& parent = *open.back();
    ordered_json* slot;
    if (parent.is_array()) {
      parent.push_back(std::move(v));
      slot = &parent.back();
    } else {
      // A key written twice would replace the value in place and shift the spliced raw texts.
      if (parent.contains(key)) throw std::logic_error("json::Writer: key \"" + key + "\" written twice");
      slot = &(parent[key] = std::move(v));
      key.clear();
    }
    if (slot->is_structured()) open.push_back(slot);
  }
};

Writer::Writer(bool pretty) : impl_(new Impl{pretty, {}, {}, {}, {}}) {}
Writer::~Writer() = default;

Writer& Writer::begin_object() { impl_->place(ordered_json::object()); return *this; }
Writer& Writer::begin_array() { impl_->place(ordered_json::array()); return *this; }
Writer& Writer::end_object() { impl_->open.pop_back(); return *this; }
Writer& Writer::end_array() { impl_->open.pop_back(); return *this; }
Writer& Writer::key(const std::string& k) { impl_->key = k; return *this; }
Writer& Writer::value(const std::string& s) { impl_->place(s); return *this; }
Writer& Writer::value(bool b) { impl_->place(b); return *this; }
Writer& Writer::value(long v) { impl_->place(v); return *this; }

Writer& Writer::number(double v, int decimals) {
  if (!std::isfinite(v)) return raw("null");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return raw(buf);
}

Writer& Writer::raw(const std::string& r) {
  if (!ordered_json::accept(r)) throw std::logic_error("json::Writer::raw: not a JSON value: " + r);
  impl_->raws.push_back(r);
  impl_->place(nullptr);
  return *this;
}

std::string Writer::str() const {
  const std::string d = dump(impl_->root, impl_->pretty);
  if (impl_->raws.empty()) return d;
  std::string out;
  size_t next = 0;
  bool in_string = false;
  for (size_t i = 0; i < d.size(); ++i) {
    const char c = d[i];
    if (in_string) {
      out += c;
      if (c == '\\') out += d[++i];
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
      out += c;
    } else if (d.compare(i, 4, "null") == 0) {
      out += impl_->raws[next++];
      i += 3;
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace json
}  // namespace cuspidal
