#include "algebra/exact_number.hpp"

#include <algorithm>
#include <cctype>

namespace cuspidal {

namespace {

// The longest prefix of s of at most n bytes that does not cut a UTF-8 sequence.
size_t utf8_prefix(const std::string& s, size_t n) {
  if (n >= s.size()) return s.size();
  while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;
  return n;
}

}  // namespace

std::string shown(const std::string& value, size_t max_bytes) {
  if (value.size() <= max_bytes) return value;
  return value.substr(0, utf8_prefix(value, max_bytes)) + "... (" + std::to_string(value.size()) + " bytes)";
}

InputError::InputError(std::string field, const std::string& problem)
    : std::runtime_error(shown(field, 80) + ": " + shown(problem, kMaxMessageBytes)),
      field_(std::move(field)),
      field_prefix_(shown(field_, 80).size() + 2) {}

bool all_digits(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

namespace {

// Optional sign then digits.
bool is_integer_literal(const std::string& s) {
  size_t i = (!s.empty() && (s[0] == '+' || s[0] == '-')) ? 1 : 0;
  return all_digits(s.substr(i));
}

std::string trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

}  // namespace

mpq_class parse_exact_number(const std::string& raw, const std::string& field) {
  const std::string text = trim(raw);
  if (text.empty()) throw InputError(field, "empty value, expected a number such as 15.91 or 1591/100");
  const size_t slash = text.find('/');
  if (slash != std::string::npos) {
    const std::string num = trim(text.substr(0, slash)), den = trim(text.substr(slash + 1));
    if (!is_integer_literal(num) || !all_digits(den))
      throw InputError(field, "'" + shown(text) + "' is not a fraction p/q of integers");
    auto significant = [](const std::string& d) {
      size_t k = d.find_first_not_of("+-0");
      return k == std::string::npos ? size_t(0) : d.size() - k;
    };
    if (significant(num) > size_t(kMaxNumberDigits) || significant(den) > size_t(kMaxNumberDigits))
      throw InputError(field, "a fraction with more than " + std::to_string(kMaxNumberDigits) +
                                  " digits in its numerator or denominator (" + std::to_string(text.size()) +
                                  " characters) is beyond the input limits");
    mpz_class q(den, 10);
    if (q == 0) throw InputError(field, "'" + shown(text) + "' has a zero denominator");
    mpq_class r(mpz_class(num[0] == '+' ? num.substr(1) : num, 10), q);
    r.canonicalize();
    return r;
  }
  size_t i = 0;
  bool negative = false;
  if (text[i] == '+' || text[i] == '-') negative = text[i++] == '-';
  std::string int_part, frac_part;
  while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) int_part += text[i++];
  if (i < text.size() && text[i] == '.') {
    ++i;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) frac_part += text[i++];
  }
  if (int_part.empty() && frac_part.empty())
    throw InputError(field, "'" + shown(text) + "' is not a number (expected e.g. 15.91, 3/2 or 1e-3)");
  long exponent = 0;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    std::string exp_text;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) exp_text += text[i++];
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) exp_text += text[i++];
    if (!is_integer_literal(exp_text)) throw InputError(field, "'" + shown(text) + "' has a malformed exponent");
    const std::string digits = exp_text.substr(exp_text[0] == '+' || exp_text[0] == '-' ? 1 : 0);
    if (digits.size() > 6 || std::stol(exp_text) > kMaxDecimalExponent ||
        std::stol(exp_text) < -kMaxDecimalExponent)
      throw InputError(field, "'" + shown(text) + "' has an exponent beyond +-" + std::to_string(kMaxDecimalExponent));
    exponent = std::stol(exp_text);
  }
  if (i != text.size())
    throw InputError(field, "'" + shown(text) + "' is not a number (unexpected character at position " +
                                std::to_string(i + 1) + ")");
  {
    // The digits of the exact value's numerator and denominator, before building them.
    // Trailing zeros of the fraction change nothing ("1.000" is 1).
    std::string frac = frac_part;
    while (!frac.empty() && frac.back() == '0') frac.pop_back();
    const std::string all = int_part + frac;
    const size_t lead = all.find_first_not_of('0');
    const long sig = lead == std::string::npos ? 0 : long(all.size() - lead);
    const long scale = exponent - long(frac.size());  // value = digits * 10^scale
    // The numerator has sig + scale digits when scale > 0; the denominator 10^-scale, when
    // scale < 0, has 1 - scale digits (before lowest terms: the bound must hold for any digits).
    if (sig > 0 && (sig + std::max(0L, scale) > kMaxNumberDigits || (scale < 0 && 1 - scale > kMaxNumberDigits)))
      throw InputError(field, "a number whose exact value needs more than " + std::to_string(kMaxNumberDigits) +
                                  " digits (" + std::to_string(text.size()) + " characters) is beyond the input limits");
  }
  mpz_class mantissa(int_part + frac_part, 10);
  exponent -= static_cast<long>(frac_part.size());
  mpz_class ten_power;
  mpz_ui_pow_ui(ten_power.get_mpz_t(), 10, static_cast<unsigned long>(exponent < 0 ? -exponent : exponent));
  mpq_class r = exponent < 0 ? mpq_class(mantissa, ten_power) : mpq_class(mantissa * ten_power);
  r.canonicalize();
  return negative ? mpq_class(-r) : r;
}

std::string exact_string(const mpq_class& x) {
  if (x.get_den() == 1) return x.get_num().get_str();
  return x.get_num().get_str() + "/" + x.get_den().get_str();
}

std::string exact_decimal_or_fraction(const mpq_class& x) {
  mpz_class den = x.get_den();
  int twos = 0, fives = 0;
  while (mpz_divisible_ui_p(den.get_mpz_t(), 2)) { den /= 2; ++twos; }
  while (mpz_divisible_ui_p(den.get_mpz_t(), 5)) { den /= 5; ++fives; }
  if (den != 1) return exact_string(x);
  const int digits = std::max(twos, fives);
  if (digits == 0) return x.get_num().get_str();
  mpz_class scale;
  mpz_ui_pow_ui(scale.get_mpz_t(), 10, digits);
  mpz_class scaled = x.get_num() * scale / x.get_den();  // exact
  const bool negative = scaled < 0;
  std::string s = (negative ? mpz_class(-scaled) : scaled).get_str();
  // A decimal that parse_exact_number would refuse (its digits beyond the limit) is written
  // p/q instead: what the engine writes, it reads back.
  if (s.size() > size_t(kMaxNumberDigits) || digits + 1 > kMaxNumberDigits) return exact_string(x);
  if (static_cast<int>(s.size()) <= digits) s = std::string(digits - s.size() + 1, '0') + s;
  s.insert(s.size() - digits, ".");
  return (negative ? "-" : "") + s;
}

}  // namespace cuspidal
