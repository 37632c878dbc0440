// The parameter file: `key = value`, one per line, `#` comments, units in
// the key names (firmware/params/field_table.h lists the keys). Host side;
// every value is checked by the shared firmware validation (validate.h),
// so a file and a link frame are held to exactly the same rules.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "aquaservo/params/param_set.h"

namespace aquaservo::plant_sim {

/// Outcome of reading a parameter file.
struct ParamFileResult {
  params::ParamSet params{};  ///< the set read (defaults for keys not given)
  bool ok = false;            ///< false: error holds the one-line reason
  std::string error;          ///< "NAME:LINE: <reason>" naming the key and its accepted range
  std::uint64_t fnv1a64 = 0;  ///< read_param_file(): FNV-1a 64 of the file's bytes (recorded in run --json)
  std::size_t bytes = 0;      ///< read_param_file(): the file's length
};

/// FNV-1a 64 (offset 0xcbf29ce484222325, prime 0x100000001b3) of text's bytes.
std::uint64_t fnv1a64(const std::string& text);

/// Parses text (named `name` in messages). Keys not given keep their
/// defaults; an unknown key, a duplicate, a malformed line or a bad value
/// is an error naming the line and the accepted range; the whole set is
/// then checked by params::validate().
ParamFileResult parse_param_text(const std::string& text, const std::string& name);

/// Reads and parses the file at path (a missing file is an error too).
ParamFileResult read_param_file(const std::string& path);

/// The set as a file: every field with a comment line giving its unit,
/// range, default and meaning. Values are written with the fewest digits
/// that read back to the identical double.
std::string format_param_file(const params::ParamSet& p);

/// The accepted range of field i in words ("10 to 2000 rad/s",
/// "paper|discrete", "-1 or +1").
std::string accepted_range(std::size_t field);

/// Field i's value in p as the file writes it.
std::string format_value(const params::ParamSet& p, std::size_t field);

/// The field reference as a Markdown table (key, unit, range, default,
/// meaning), generated from the field table for docs/commissioning.md.
std::string param_reference_markdown();

}  // namespace aquaservo::plant_sim
