// parse_exact_number on arbitrary text: an exact rational or an InputError, within the digit
// limit; its canonical strings parse back to the same value.
#include <cstdlib>
#include <string>

#include "algebra/exact_number.hpp"
#include "tests/fuzz/fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  mpq_class x;
  try {
    x = cuspidal::parse_exact_number(text, "x");
  } catch (const cuspidal::InputError& e) {
    if (std::string(e.what()).size() > 800) std::abort();  // a message echoing the whole value
    return 0;
  }
  // Within the limits: numerator and denominator of at most kMaxNumberDigits digits.
  // (mpz_sizeinbase may say one digit more than there are: the string decides.)
  if (mpz_class(x.get_num()).get_str().size() > size_t(cuspidal::kMaxNumberDigits) + (x < 0) ||
      mpz_class(x.get_den()).get_str().size() > size_t(cuspidal::kMaxNumberDigits))
    std::abort();
  if (cuspidal::parse_exact_number(cuspidal::exact_string(x), "x") != x) std::abort();
  if (cuspidal::parse_exact_number(cuspidal::exact_decimal_or_fraction(x), "x") != x) std::abort();
  return 0;
}
