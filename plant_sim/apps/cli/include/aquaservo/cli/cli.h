// Command-line parsing shared by aquasim and aquabench: every value is checked against a stated
// range; a bad one raises UsageError, which main turns into one line on
// stderr and exit code 2 before any output file is touched.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace aquaservo::cli {

/// Exit code for bad input.
inline constexpr int kUsageExit = 2;

/// A rejected command line; what() is the one-line message.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Walks argv after the subcommand: flags with one value each, or bare.
class Args {
 public:
  Args(int argc, char** argv, int first) : argv_(argv + first, argv + argc) {}
  /// Next flag name, or false at the end. A non-flag word is an error.
  bool next_flag(std::string& flag);
  /// The value following the current flag.
  std::string value(const std::string& flag);

 private:
  std::vector<std::string> argv_;
  std::size_t pos_ = 0;
};

/// Parses a finite double in [lo, hi]; unit is used in the message.
double parse_number(const std::string& flag, const std::string& text, double lo, double hi,
                    const char* unit);

/// Parses a whole number in [lo, hi] (|values| < 2^53); unit is used in
/// the message.
std::int64_t parse_int(const std::string& flag, const std::string& text, std::int64_t lo,
                       std::int64_t hi, const char* unit);

/// Parses an unsigned 64-bit integer (decimal).
std::uint64_t parse_u64(const std::string& flag, const std::string& text);

/// Parses a converter resolution: 0 (ideal) or 8..24 bits.
int parse_bits(const std::string& flag, const std::string& text);

/// Returns the index of text in choices, or raises naming the accepted set.
int parse_choice(const std::string& flag, const std::string& text,
                 const std::vector<std::string>& choices);

/// Raises UsageError unless a file can be created at path.
void require_creatable(const std::string& flag, const std::string& path);

/// Writes content atomically or raises UsageError naming the flag.
void write_output(const std::string& flag, const std::string& path, const std::string& content);

}  // namespace aquaservo::cli
