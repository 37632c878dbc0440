// The parameter file: `key = value`, one per line, `#` comments, units in
// the key names (firmware/params/field_table.h lists the keys). Host side;
// every value is checked by the shared firmware validation (validate.h),
// so a file and a link frame are held to exactly the same rules.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "aquaservo/params/param_set.h"
#include "aquaservo/plant_sim/physical_axis.h"

namespace aquaservo::plant_sim {

/// A file's physical description (physical_axis.h) and what it gave.
struct PhysicalSection {
  PhysicalAxis axis{};        ///< the physical keys (defaults for those not given)
  DerivedPlant derived{};     ///< the model derived from them
  bool plant_given[3] = {};   ///< plant.kqa / plant.wn / plant.damping given: they override
};

/// Outcome of reading a parameter file.
struct ParamFileResult {
  params::ParamSet params{};  ///< the set read (defaults for keys not given; plant.* derived)
  std::optional<PhysicalSection> physical;  ///< set when the file has physical keys
  std::vector<std::string> warnings;  ///< one line each ("NAME:LINE: ..."), e.g. overrides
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
/// then checked by params::validate(). Physical keys (cylinder.*, load.*,
/// supply.*, valve.rated_*, fluid.*), when any is given, must include the
/// required ones; the plant.* fields are then derived from them, and a
/// plant.* key given as well overrides its derived value with a warning.
ParamFileResult parse_param_text(const std::string& text, const std::string& name);

/// Reads and parses the file at path (a missing file is an error too).
ParamFileResult read_param_file(const std::string& path);

/// The set as a file: every field with a comment line giving its unit,
/// range, default and meaning. Values are written with the fewest digits
/// that read back to the identical double.
/// With physical, the physical keys come first with the derivation as
/// comments, and the derived plant.* lines are written as comments (a
/// plant.* key the file gave stays a key): the output reads back to the
/// same set without a warning.
std::string format_param_file(const params::ParamSet& p,
                              const PhysicalSection* physical = nullptr);

/// The nonlinear cylinder a parameter file describes, for --plant
/// nonlinear: the physical axis's (derived), else the documented default
/// cylinder recalibrated (linearise.h calibrate()) to the set's plant.*
/// and stroke; exactly nonlinear_defaults() for the default plant and
/// stroke. note says which, in one line. False with the reason in why
/// (the nonlinear plant's retracted end stop is position 0: stroke.min_m
/// must be 0; a calibration that does not converge).
bool nonlinear_cylinder_of(const params::ParamSet& set, const PhysicalSection* physical,
                           CylinderParams& out, std::string& note, std::string& why);

/// The accepted range of field i in words ("10 to 2000 rad/s",
/// "paper|discrete", "-1 or +1").
std::string accepted_range(std::size_t field);

/// Field i's value in p as the file writes it.
std::string format_value(const params::ParamSet& p, std::size_t field);

/// The field reference as a Markdown table (key, unit, range, default,
/// meaning), generated from the field table for docs/commissioning.md.
std::string param_reference_markdown();

}  // namespace aquaservo::plant_sim
