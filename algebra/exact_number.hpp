// Exact rationals from the user's strings: "15.91" is 1591/100, never a double.
#pragma once
#include <gmpxx.h>
#include <stdexcept>
#include <string>

namespace cuspidal {

// Bad input from the user: names the field (a flag, a JSON key, a column) and the problem.
// The command line turns it into a message on stderr and exit status 2.
// A message never grows past kMaxMessageBytes (an echoed 100 KB value is cut, see shown()).
class InputError : public std::runtime_error {
 public:
  InputError(std::string field, const std::string& problem);
  const std::string& field() const { return field_; }
  // The message without the field.
  std::string problem() const { return std::string(what()).substr(field_prefix_); }

 private:
  std::string field_;
  size_t field_prefix_ = 0;
};

constexpr size_t kMaxMessageBytes = 600;

// A value as a message echoes it: at most max_bytes of it (cut at a character boundary), with
// its length said when it is cut: "xxxx... (100000 bytes)".
std::string shown(const std::string& value, size_t max_bytes = 60);

// Parses a decimal ("-1.25", "3", ".5", "2.5e-3") or a fraction ("p/q", integers) exactly.
// Exponents beyond +-kMaxDecimalExponent are refused: they are typing errors, not geometry.
mpq_class parse_exact_number(const std::string& text, const std::string& field);

// A non-empty run of the decimal digits 0-9 (no sign, no space).
bool all_digits(const std::string& s);

constexpr int kMaxDecimalExponent = 1000;
// The numerator and the denominator of a number read from text have at most this many decimal
// digits (a length of a real design has fewer than 20): beyond, the exact engine's integers
// would grow without bound, so such input is refused at the edge (docs/architecture.md).
constexpr int kMaxNumberDigits = 100;
// The lengths of a design and the L1 of a slice lie within this factor of each other (the
// exact engine's time grows with the digits of their ratio).
constexpr double kMaxLengthRatioExponent = 12;  // 10^12

// Canonical exact string: "p/q" in lowest terms, or "p" for an integer.
std::string exact_string(const mpq_class& x);

// Shortest exact decimal when the denominator is 2^a 5^b and the decimal stays within the
// digit limit (parse_exact_number reads it back), else "p/q".
std::string exact_decimal_or_fraction(const mpq_class& x);

}  // namespace cuspidal
