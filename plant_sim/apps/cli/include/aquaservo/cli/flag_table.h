// One table per command drives parsing, validation and --help, so the help
// and the errors cannot disagree. A command's table is a list of Flag
// entries built with the factories below; each entry is bound to the
// variable it fills, and the default shown in help is that variable's value
// when the table is built.
//
//   RunOptions o;
//   const cli::Command cmd{"aquasim run", "one closed-loop run", {
//       cli::number("--kp", "V_PER_M", "V/m", o.kp, 0, 3e4, "outer-loop position gain"),
//       cli::choice("--scenario", o.scenario, {"short", "long"}, "trajectory").needed(),
//       cli::output("--csv", o.csv, "trace as CSV", cli::kStdoutAllowed)}};
//   if (!cli::parse(cmd, argc, argv)) return 0;  // --help was printed
//
// Adding a flag is one entry. A flag that fits no factory is a Flag with its
// own apply(); it must raise UsageError via cli::refuse() so its message
// carries the same accepted range as its help line.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

#include "aquaservo/cli/errors.h"

namespace aquaservo::cli {

/// What a flag's value is; numeric kinds carry lo/hi for tests and help.
enum class Kind { kNumber, kInteger, kChoice, kSwitch, kText, kOutput };

struct Flag;

/// Parses, validates and stores a flag's value (empty for a switch);
/// raises UsageError (via refuse()) on a bad value.
using Apply = std::function<void(const Flag& self, const std::string& value)>;

/// One entry of a command's table.
struct Flag {
  std::string name;      ///< "--kp"
  std::string value;     ///< name of the value in help ("V_PER_M"); empty for a switch (no value)
  std::string unit;      ///< "V/m", "s", "" when none
  std::string fallback;  ///< the default as shown in help ("2500", "off", "none")
  std::string accepts;   ///< accepted values as shown in help and errors ("[0, 30000]")
  std::string help;      ///< one line: what the flag does
  Apply apply;           ///< parse + validate + store
  Kind kind = Kind::kText;
  std::string lo, hi;    ///< kNumber/kInteger: the closed range apply() enforces, as text
  std::vector<std::string> choices;  ///< kChoice: accepted words
  bool required = false;    ///< the command refuses to run without it
  bool repeatable = false;  ///< may be given more than once (apply sees each)

  /// This flag must be given.
  Flag needed() &&;
  /// This flag may be given more than once.
  Flag repeats() &&;
  /// Runs after() once the value was accepted (e.g. to record "given").
  Flag also(std::function<void()> after) &&;
  /// Shows text as the default in help (when the default is not a value,
  /// e.g. "the measured start position").
  Flag defaults_to(std::string text) &&;
};

/// "accepts unit", e.g. "[0, 30000] V/m": the text both help and errors use.
std::string accepted(const Flag& f);

/// Raises UsageError "<flag>: expected <accepted>, got '<value>'".
[[noreturn]] void refuse(const Flag& f, const std::string& value);

/// A finite number in [lo, hi], stored as double.
Flag number(std::string name, std::string value, std::string unit, double& target, double lo,
            double hi, std::string help);
/// A finite number in [lo, hi], stored as float (firmware configuration).
Flag number(std::string name, std::string value, std::string unit, float& target, double lo,
            double hi, std::string help);

/// An integer in [lo, hi] for any integer target type (decimal digits only).
Flag integer_flag(std::string name, std::string value, std::string unit, std::int64_t lo,
                  std::int64_t hi, std::string fallback, std::string help,
                  std::function<void(std::int64_t)> store);
/// The unsigned 64-bit form (seeds: [0, 2^64 - 1]).
Flag integer(std::string name, std::string value, std::string unit, std::uint64_t& target,
             std::uint64_t lo, std::uint64_t hi, std::string help);
template <class Int>
  requires(std::is_integral_v<Int> && !std::is_same_v<Int, std::uint64_t> && !std::is_same_v<Int, bool>)
Flag integer(std::string name, std::string value, std::string unit, Int& target,
             std::type_identity_t<Int> lo, std::type_identity_t<Int> hi, std::string help) {
  return integer_flag(std::move(name), std::move(value), std::move(unit), static_cast<std::int64_t>(lo),
                      static_cast<std::int64_t>(hi), std::to_string(target), std::move(help),
                      [&target](std::int64_t v) { target = static_cast<Int>(v); });
}

/// One of the words in names; stores its index (cast to the enum E).
Flag choice_flag(std::string name, std::vector<std::string> names, int current, std::string help,
                 std::function<void(int)> store);
template <class E>
Flag choice(std::string name, E& target, std::vector<std::string> names, std::string help) {
  return choice_flag(std::move(name), std::move(names), static_cast<int>(target), std::move(help),
                     [&target](int i) { target = static_cast<E>(i); });
}

/// A switch without a value: sets target to true.
Flag option(std::string name, bool& target, std::string help);

/// Checks an input value (a file, a device); raises UsageError via refuse()
/// or with its own one-line reason naming the flag.
using Check = std::function<void(const Flag& self, const std::string& value)>;

/// A free-text value (input file, device, directory); accepts describes it
/// for help ("an ARM ELF file"); check (optional) validates it. Empty
/// values and values starting with '-' (a forgotten value) are refused.
Flag text(std::string name, std::string value, std::string& target, std::string accepts,
          std::string help, Check check = {});

/// Whether an output flag takes "-" to mean standard output.
enum StdoutUse { kFileOnly, kStdoutAllowed };

/// An output file, checked as creatable before the run; two output flags
/// naming the same file are refused. Values starting with '-' (other than
/// "-" itself where allowed) are refused as a likely forgotten value.
Flag output(std::string name, std::string& target, std::string help, StdoutUse use = kFileOnly);

/// Words that are not flags (input files of `aquasim plot`): collected in
/// order into `into`; a command without operands refuses any stray word.
struct Operands {
  std::string value;  ///< name of the words in help ("CSV..." reads: one or more CSV files)
  std::string help;   ///< one line
  std::vector<std::string>* into = nullptr;
  std::size_t min = 1;  ///< fewest accepted
};

/// A command: "tool command", a summary line, its flag table and optional
/// notes (printed after the flags: scenarios' end points, examples).
struct Command {
  std::string usage;    ///< "aquasim run"
  std::string summary;  ///< one line
  std::vector<Flag> flags;
  std::string notes;    ///< more help text, may be empty
  Operands operands{};  ///< none unless operands.into is set
};

/// The command's --help text: usage, summary, one block per flag with its
/// accepted range, unit and default, then the notes.
std::string help_text(const Command& c);

/// Parses argv[first..] against c's table, applying each flag. Returns
/// false when --help or -h stands at a flag position (the help was printed
/// on stdout; exit 0). Raises UsageError for anything else that is wrong:
/// unknown flag, stray word, missing/bad value, repeated or missing
/// required flag, two outputs naming one file.
bool parse(const Command& c, int argc, char** argv, int first = 1);

}  // namespace aquaservo::cli
