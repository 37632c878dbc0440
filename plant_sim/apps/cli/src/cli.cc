#include "aquaservo/cli/cli.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "aquaservo/plant_sim/output_file.h"

namespace aquaservo::cli {

bool Args::next_flag(std::string& flag) {
  if (pos_ >= argv_.size()) return false;
  flag = argv_[pos_++];
  if (flag.size() < 3 || flag.compare(0, 2, "--") != 0)
    throw UsageError("unexpected argument '" + flag + "' (flags start with --)");
  return true;
}

std::string Args::value(const std::string& flag) {
  if (pos_ >= argv_.size()) throw UsageError(flag + ": missing value");
  return argv_[pos_++];
}

double parse_number(const std::string& flag, const std::string& text, double lo, double hi,
                    const char* unit) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  char buf[96];
  std::snprintf(buf, sizeof buf, "[%g, %g] %s", lo, hi, unit);
  const std::string range = buf;
  if (text.empty() || end == text.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    throw UsageError(flag + ": expected a number in " + range + ", got '" + text + "'");
  if (v < lo || v > hi)
    throw UsageError(flag + ": " + text + " is outside the accepted range " + range);
  return v;
}

std::int64_t parse_int(const std::string& flag, const std::string& text, std::int64_t lo,
                       std::int64_t hi, const char* unit) {
  const double v = parse_number(flag, text, static_cast<double>(lo), static_cast<double>(hi), unit);
  if (v != std::floor(v))
    throw UsageError(flag + ": expected an integer in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "] " + unit + ", got '" + text + "'");
  return static_cast<std::int64_t>(v);
}

std::uint64_t parse_u64(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (text.empty() || text[0] == '-' || *end != '\0' || errno == ERANGE)
    throw UsageError(flag + ": expected an integer in [0, 18446744073709551615], got '" + text + "'");
  return v;
}

int parse_bits(const std::string& flag, const std::string& text) {
  const std::int64_t v = parse_int(flag, text, 0, 24, "bits (0 = ideal, else 8..24)");
  if (v != 0 && v < 8)
    throw UsageError(flag + ": expected 0 (ideal) or an integer in [8, 24] bits, got '" + text + "'");
  return static_cast<int>(v);
}

int parse_choice(const std::string& flag, const std::string& text,
                 const std::vector<std::string>& choices) {
  std::string accepted;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (choices[i] == text) return static_cast<int>(i);
    accepted += (i ? "|" : "") + choices[i];
  }
  throw UsageError(flag + ": expected one of " + accepted + ", got '" + text + "'");
}

void require_creatable(const std::string& flag, const std::string& path) {
  std::string why;
  if (!plant_sim::can_create(path, why)) throw UsageError(flag + ": " + why);
}

void write_output(const std::string& flag, const std::string& path, const std::string& content) {
  std::string why;
  if (!plant_sim::write_file_atomic(path, content, why)) throw UsageError(flag + ": " + why);
}

}  // namespace aquaservo::cli
