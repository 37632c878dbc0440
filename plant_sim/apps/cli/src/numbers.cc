#include "aquaservo/cli/numbers.h"

#include <charconv>
#include <cmath>
#include <system_error>

namespace aquaservo::cli {
namespace {

bool digit(char c) { return c >= '0' && c <= '9'; }

// Plain decimal: -? (digits [. digits*] | . digits) ([eE] [+-]? digits)?
bool plain_decimal(const std::string& s) {
  std::size_t i = 0, n = s.size();
  if (i < n && s[i] == '-') ++i;
  std::size_t mantissa_digits = 0;
  while (i < n && digit(s[i])) ++i, ++mantissa_digits;
  if (i < n && s[i] == '.') {
    ++i;
    while (i < n && digit(s[i])) ++i, ++mantissa_digits;
  }
  if (mantissa_digits == 0) return false;
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t exp_digits = 0;
    while (i < n && digit(s[i])) ++i, ++exp_digits;
    if (exp_digits == 0) return false;
  }
  return i == n;
}

bool plain_integer(const std::string& s, bool allow_minus) {
  std::size_t i = (allow_minus && !s.empty() && s[0] == '-') ? 1 : 0;
  if (i == s.size()) return false;
  for (; i < s.size(); ++i)
    if (!digit(s[i])) return false;
  return true;
}

}  // namespace

std::optional<double> decimal(const std::string& text) {
  if (!plain_decimal(text)) return std::nullopt;
  double v = 0;
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, v, std::chars_format::general);
  if (r.ec != std::errc{} || r.ptr != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<std::int64_t> decimal_int(const std::string& text) {
  if (!plain_integer(text, true)) return std::nullopt;
  std::int64_t v = 0;
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, v);
  if (r.ec != std::errc{} || r.ptr != end) return std::nullopt;
  return v;
}

std::optional<std::uint64_t> decimal_uint(const std::string& text) {
  if (!plain_integer(text, false)) return std::nullopt;
  std::uint64_t v = 0;
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, v);
  if (r.ec != std::errc{} || r.ptr != end) return std::nullopt;
  return v;
}

std::string shortest(double v) {
  // A firmware value widened to double (exactly a float) prints as the
  // float it is: "0.01", not "0.009999999776482582". Every other double
  // prints as the shortest text that reads back as exactly itself.
  if (static_cast<double>(static_cast<float>(v)) == v) return shortest(static_cast<float>(v));
  return shortest_double(v);
}

std::string shortest_double(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string shortest(float v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace aquaservo::cli
