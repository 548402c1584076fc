#include "apps/io/json.hpp"

#include <cctype>
#include <cstdio>

namespace cuspidal {
namespace json {

const Value* Value::find(const std::string& key) const {
  if (type != Object) return nullptr;
  for (const auto& [k, v] : object)
    if (k == key) return &v;
  return nullptr;
}

namespace {

struct Parser {
  const std::string& s;
  size_t i = 0;
  int depth = 0;

  [[noreturn]] void fail(const std::string& what) {
    throw ParseError("invalid JSON at byte " + std::to_string(i) + ": " + what);
  }
  void ws() {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\n' || s[i] == '\r')) ++i;
  }
  bool eat(char c) {
    ws();
    if (i < s.size() && s[i] == c) { ++i; return true; }
    return false;
  }
  Value value() {
    if (++depth > 64) fail("nesting too deep");
    ws();
    if (i >= s.size()) fail("unexpected end");
    Value v;
    const char c = s[i];
    if (c == '{') {
      ++i;
      v.type = Value::Object;
      if (!eat('}')) {
        do {
          ws();
          if (i >= s.size() || s[i] != '"') fail("expected a key string");
          std::string k = string();
          if (!eat(':')) fail("expected ':'");
          v.object.emplace_back(std::move(k), value());
        } while (eat(','));
        if (!eat('}')) fail("expected '}' or ','");
      }
    } else if (c == '[') {
      ++i;
      v.type = Value::Array;
      if (!eat(']')) {
        do v.array.push_back(value());
        while (eat(','));
        if (!eat(']')) fail("expected ']' or ','");
      }
    } else if (c == '"') {
      v.type = Value::String;
      v.text = string();
    } else if (s.compare(i, 4, "true") == 0) {
      v.type = Value::Bool; v.boolean = true; i += 4;
    } else if (s.compare(i, 5, "false") == 0) {
      v.type = Value::Bool; i += 5;
    } else if (s.compare(i, 4, "null") == 0) {
      i += 4;
    } else if (c == '-' || std::isdigit(static_cast<unsigned char>(c))) {
      v.type = Value::Number;
      const size_t b = i;
      if (s[i] == '-') ++i;
      while (i < s.size() && (std::isdigit(static_cast<unsigned char>(s[i])) || s[i] == '.' || s[i] == 'e' ||
                              s[i] == 'E' || s[i] == '+' || s[i] == '-'))
        ++i;
      v.text = s.substr(b, i - b);
    } else {
      fail("unexpected character");
    }
    --depth;
    return v;
  }
  std::string string() {
    ++i;  // opening quote
    std::string out;
    while (i < s.size() && s[i] != '"') {
      char c = s[i++];
      if (static_cast<unsigned char>(c) < 0x20) fail("control character in string");
      if (c == '\\') {
        if (i >= s.size()) fail("bad escape");
        char e = s[i++];
        switch (e) {
          case '"': out += '"'; break;
          case '\\': out += '\\'; break;
          case '/': out += '/'; break;
          case 'b': out += '\b'; break;
          case 'f': out += '\f'; break;
          case 'n': out += '\n'; break;
          case 'r': out += '\r'; break;
          case 't': out += '\t'; break;
          case 'u': {
            if (i + 4 > s.size()) fail("bad \\u escape");
            unsigned code = 0;
            for (int k = 0; k < 4; ++k) {
              char h = s[i++];
              if (!std::isxdigit(static_cast<unsigned char>(h))) fail("bad \\u escape");
              code = code * 16 + unsigned(std::isdigit(static_cast<unsigned char>(h)) ? h - '0' : (std::tolower(h) - 'a' + 10));
            }
            if (code < 0x80) out += char(code);
            else if (code < 0x800) { out += char(0xC0 | (code >> 6)); out += char(0x80 | (code & 0x3F)); }
            else { out += char(0xE0 | (code >> 12)); out += char(0x80 | ((code >> 6) & 0x3F)); out += char(0x80 | (code & 0x3F)); }
            break;
          }
          default: fail("bad escape");
        }
      } else {
        out += c;
      }
    }
    if (i >= s.size()) fail("unterminated string");
    ++i;
    return out;
  }
};

}  // namespace

Value parse(const std::string& text) {
  Parser p{text};
  Value v = p.value();
  p.ws();
  if (p.i != text.size()) p.fail("trailing characters");
  return v;
}

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += char(c);
        }
    }
  }
  return out + "\"";
}

void Writer::newline() {
  if (!pretty_) return;
  out_ += '\n';
  out_.append(2 * first_.size(), ' ');
}

void Writer::separator() {
  if (after_key_) { after_key_ = false; return; }
  if (!first_.empty()) {
    if (!first_.back()) out_ += ',';
    first_.back() = false;
    newline();
  }
}

Writer& Writer::begin_object() { separator(); out_ += '{'; first_.push_back(true); return *this; }
Writer& Writer::begin_array() { separator(); out_ += '['; first_.push_back(true); return *this; }
Writer& Writer::end_object() {
  const bool empty = first_.back();
  first_.pop_back();
  if (!empty) newline();
  out_ += '}';
  return *this;
}
Writer& Writer::end_array() {
  const bool empty = first_.back();
  first_.pop_back();
  if (!empty) newline();
  out_ += ']';
  return *this;
}
Writer& Writer::key(const std::string& k) {
  separator();
  out_ += quote(k);
  out_ += pretty_ ? ": " : ":";
  after_key_ = true;
  return *this;
}
Writer& Writer::value(const std::string& s) { separator(); out_ += quote(s); return *this; }
Writer& Writer::value(bool b) { separator(); out_ += b ? "true" : "false"; return *this; }
Writer& Writer::value(long v) { separator(); out_ += std::to_string(v); return *this; }
Writer& Writer::number(double v, int decimals) {
  separator();
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  out_ += buf;
  return *this;
}
Writer& Writer::raw(const std::string& r) { separator(); out_ += r; return *this; }

}  // namespace json
}  // namespace cuspidal
