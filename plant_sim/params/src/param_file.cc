#include "aquaservo/plant_sim/param_file.h"

#include <optional>
#include <sstream>
#include <vector>

#include "aquaservo/cli/numbers.h"
#include "aquaservo/plant_sim/input_file.h"
#include "aquaservo/params/field_table.h"
#include "aquaservo/params/validate.h"
#include "aquaservo/core/model.h"
#include "aquaservo/params/design_check.h"
#include "aquaservo/plant_sim/linearise.h"

namespace aquaservo::plant_sim {

using params::Field;
using params::kFieldCount;
using params::kFields;
using params::Kind;

namespace {

// The model's three fields, which a physical description derives.
constexpr const char* kPlantKeys[3] = {"plant.kqa_m_per_s_per_v", "plant.wn_rad_s", "plant.damping"};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// Text -> value in the field's encoding; false when it is not a value of
// that kind at all (range is checked by the shared code afterwards).
bool parse_value(const Field& f, const std::string& text, double& out) {
  if (f.kind == Kind::kChoice) {
    for (std::uint8_t i = 0; i < f.choices.count; ++i)
      if (text == f.choices.names[i]) {
        out = i;
        return true;
      }
    return false;
  }
  if (f.auto_ok && text == "auto") {
    out = params::kAuto;
    return true;
  }
  // A sign may be written +1; every other number is a plain decimal.
  const std::string t = f.kind == Kind::kSign && text.size() > 1 && text[0] == '+' ? text.substr(1) : text;
  const std::optional<double> v = cli::decimal(t);
  if (!v || (f.auto_ok && *v == params::kAuto)) return false;  // auto only as "auto"

  out = *v;
  return true;
}

}  // namespace

std::string accepted_range(std::size_t i) {
  const Field& f = kFields[i];
  switch (f.kind) {
    case Kind::kChoice: {
      std::string s;
      for (std::uint8_t c = 0; c < f.choices.count; ++c) {
        if (c) s += '|';
        s += f.choices.names[c];
      }
      return s;
    }
    case Kind::kSign: return "-1 or +1";
    case Kind::kReal: break;
  }
  std::string s = cli::shortest(f.min) + " to " + cli::shortest(f.max);
  if (std::string(f.unit) != "-") s += std::string(" ") + f.unit;
  if (f.auto_ok) s += ", or auto";
  return s;
}

std::string format_value(const params::ParamSet& p, std::size_t i) {
  const Field& f = kFields[i];
  const double v = params::get(p, f);
  switch (f.kind) {
    case Kind::kChoice: return f.choices.names[static_cast<std::size_t>(v)];
    case Kind::kSign: return v > 0 ? "+1" : "-1";
    case Kind::kReal: break;
  }
  if (f.auto_ok && v == params::kAuto) return "auto";
  // The set holds doubles: the text reads back as exactly this double, so
  // a file written here and read back gives the identical set.
  return cli::shortest_double(v);
}

ParamFileResult parse_param_text(const std::string& text, const std::string& name) {
  ParamFileResult r;
  r.params = params::kDefaults;
  std::vector<int> set_on_line(kFieldCount, 0);
  std::istringstream in(text);
  std::string raw;
  int line_no = 0;
  const auto fail = [&](int line, const std::string& msg) {
    r.ok = false;
    r.error = name + ":" + std::to_string(line) + ": " + msg;
    return r;
  };
  std::vector<int> physical_on_line(kPhysicalKeyCount, 0);
  PhysicalSection phys;
  while (std::getline(in, raw)) {
    ++line_no;
    const auto hash = raw.find('#');
    const std::string line = trim(hash == std::string::npos ? raw : raw.substr(0, hash));
    if (line.empty()) continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos)
      return fail(line_no, "expected 'key = value', got '" + line + "'");
    const std::string key = trim(line.substr(0, eq));
    const std::string value = trim(line.substr(eq + 1));
    const std::size_t i = params::find_field(key.c_str());
    if (i == kFieldCount) {
      const std::size_t k = find_physical_key(key);
      if (k == kPhysicalKeyCount)
        return fail(line_no, "unknown key '" + key + "' (aquasim params lists every key)");
      if (physical_on_line[k] != 0)
        return fail(line_no, "duplicate key '" + key + "' (first set on line " +
                                 std::to_string(physical_on_line[k]) + ")");
      physical_on_line[k] = line_no;
      std::string why;
      if (!set_physical(phys.axis, k, value, why)) return fail(line_no, key + " = '" + value + "': " + why);
      continue;
    }
    if (set_on_line[i] != 0)
      return fail(line_no, "duplicate key '" + key + "' (first set on line " +
                               std::to_string(set_on_line[i]) + ")");
    set_on_line[i] = line_no;
    double v = 0.0;
    const bool parsed = parse_value(kFields[i], value, v);
    const params::ParamCode code =
        parsed ? params::check_value(kFields[i], v) : params::ParamCode::kNotANumber;
    if (code != params::ParamCode::kOk)
      return fail(line_no, key + " = '" + value + "': " +
                               (parsed ? params::describe(code) : "not a value of this key") +
                               "; accepted: " + accepted_range(i));
    params::set(r.params, kFields[i], v);
  }
  bool any_physical = false;
  for (const int l : physical_on_line) any_physical = any_physical || l != 0;
  if (any_physical) {
    for (std::size_t k = 0; k < kPhysicalKeyCount; ++k)
      if (kPhysicalKeys[k].required && physical_on_line[k] == 0) {
        r.ok = false;
        r.error = name + ": " + kPhysicalKeys[k].key +
                  " is missing (a physical axis needs bore, rod, mass, supply pressure and rated flow)";
        return r;
      }
    phys.derived = derive_plant(phys.axis, r.params.stroke_min_m, r.params.stroke_max_m,
                                core::kSupplyLimitV);
    if (!phys.derived.ok) {
      r.ok = false;
      r.error = name + ": physical axis: " + phys.derived.error;
      return r;
    }
    const double derived[3] = {phys.derived.plant.kqa_mps_per_v, phys.derived.plant.wn_rad_s,
                               phys.derived.plant.delta};
    for (int j = 0; j < 3; ++j) {
      const std::size_t f = params::find_field(kPlantKeys[j]);
      phys.plant_given[j] = set_on_line[f] != 0;
      if (phys.plant_given[j]) {
        r.warnings.push_back(name + ":" + std::to_string(set_on_line[f]) + ": " + kPlantKeys[j] +
                             " = " + format_value(r.params, f) + " overrides the value derived " +
                             "from the physical keys, " + cli::shortest(derived[j]));
        continue;
      }
      if (params::check_value(kFields[f], derived[j]) != params::ParamCode::kOk) {
        r.ok = false;
        r.error = name + ": physical axis: the derived " + kPlantKeys[j] + " = " +
                  cli::shortest(derived[j]) + " is outside its accepted range, " + accepted_range(f);
        return r;
      }
      params::set(r.params, kFields[f], derived[j]);
      set_on_line[f] = physical_on_line[0];  // errors about it point at the description
    }
    r.physical = phys;
  }
  const params::ParamError e = params::validate(r.params);
  if (!e.ok()) {
    const int line = set_on_line[e.field];
    r.ok = false;
    r.error = name;
    if (line != 0) {
      r.error += ':';
      r.error += std::to_string(line);
    }
    r.error += std::string(": ") + kFields[e.field].key + ": " + params::describe(e.code);
    return r;
  }
  r.ok = true;
  return r;
}

ParamFileResult read_param_file(const std::string& path) {
  // A parameter file is a few kB; 1 MiB bounds a wrong path's read.
  std::string text, why;
  if (!read_text_file(path, text, why, std::size_t{1} << 20)) {
    ParamFileResult r;
    r.error = why + " (expected a parameter file)";
    return r;
  }
  ParamFileResult r = parse_param_text(text, path);
  r.fnv1a64 = fnv1a64(text);
  r.bytes = text.size();
  return r;
}

std::uint64_t fnv1a64(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char b : text) {
    h ^= b;
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string format_param_file(const params::ParamSet& p, const PhysicalSection* physical) {
  std::string s =
      "# aquaservo axis parameters: key = value, one per line; '#' starts a comment.\n"
      "# Keys not given keep their defaults. Units are in the key names.\n";
  if (physical != nullptr) {
    s += "\n# The axis as its data sheets describe it (host-side keys; the board stores plant.*).\n";
    for (std::size_t k = 0; k < kPhysicalKeyCount; ++k) {
      const PhysicalKey& pk = kPhysicalKeys[k];
      s += "# " + std::string(pk.help) + "; " + pk.unit + "\n";
      s += std::string(pk.key) + " = " + physical_value(physical->axis, k) + "\n";
    }
    s += describe_derivation(physical->axis, physical->derived);
  }
  std::string section;
  for (std::size_t i = 0; i < kFieldCount; ++i) {
    const Field& f = kFields[i];
    const std::string key = f.key;
    const std::string sec = key.substr(0, key.find('.'));
    if (sec != section) {
      s += "\n";
      section = sec;
    }
    s += "# " + std::string(f.help) + "; " + accepted_range(i) + "; default " +
         format_value(params::kDefaults, i) + "\n";
    // A derived plant value is the description's, written as a comment so
    // the file reads back without overriding it.
    bool derived = false;
    for (int j = 0; j < 3 && physical != nullptr; ++j)
      derived = derived || (i == params::find_field(kPlantKeys[j]) && !physical->plant_given[j]);
    s += (derived ? "# (derived) " : "") + key + " = " + format_value(p, i) + "\n";
  }
  return s;
}

bool nonlinear_cylinder_of(const params::ParamSet& set, const PhysicalSection* physical,
                           CylinderParams& out, std::string& note, std::string& why) {
  if (set.stroke_min_m != 0.0) {
    why = "the nonlinear plant's retracted end stop is at 0 m: stroke.min_m must be 0 (it is " +
          cli::shortest(set.stroke_min_m) + ")";
    return false;
  }
  if (physical != nullptr) {
    out = physical->derived.cylinder;
    // plant.* given beside the physical keys override the derivation for
    // the design; the simulated cylinder stays the physical one.
    note = "nonlinear plant from the physical keys (bore " + cli::shortest(physical->axis.bore_mm) +
           " mm, mass " + cli::shortest(physical->axis.mass_kg) + " kg)";
    return true;
  }
  const core::PlantParams plant = params::plant_of(set);
  CylinderParams base = nonlinear_defaults();
  const bool nominal = plant.kqa_mps_per_v == core::kNominalPlant.kqa_mps_per_v &&
                       plant.wn_rad_s == core::kNominalPlant.wn_rad_s &&
                       plant.delta == core::kNominalPlant.delta;
  if (nominal && set.stroke_max_m == base.stroke_m) {
    out = base;
    note = "nonlinear plant: the default cylinder (docs/nonlinear_model.md)";
    return true;
  }
  base.stroke_m = set.stroke_max_m;
  bool ok = false;
  out = calibrate(base, plant, &ok);
  if (!ok) {
    why = "the default cylinder cannot be calibrated to this plant.* (give the physical keys)";
    return false;
  }
  note = "nonlinear plant: the default cylinder recalibrated to the file's Kqa " +
         cli::shortest(plant.kqa_mps_per_v) + ", wn " + cli::shortest(plant.wn_rad_s) + ", delta " +
         cli::shortest(plant.delta) + ", stroke " + cli::shortest(set.stroke_max_m) + " m";
  return true;
}

std::string param_reference_markdown() {
  std::string s = "| key | unit | accepted | default | meaning |\n|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < kFieldCount; ++i) {
    const Field& f = kFields[i];
    s += "| `" + std::string(f.key) + "` | " + f.unit + " | " + accepted_range(i) + " | " +
         format_value(params::kDefaults, i) + " | " + f.help + " |\n";
  }
  // The physical keys: host-side, the model above derived from them.
  s += "\nPhysical keys (host-side; given, they derive plant.*; required when any is given: " ;
  bool first = true;
  for (std::size_t k = 0; k < kPhysicalKeyCount; ++k)
    if (kPhysicalKeys[k].required) {
      s += std::string(first ? "" : ", ") + "`" + kPhysicalKeys[k].key + "`";
      first = false;
    }
  s += "):\n\n| key | unit | accepted | default | meaning |\n|---|---|---|---|---|\n";
  const PhysicalAxis defaults{};
  for (std::size_t k = 0; k < kPhysicalKeyCount; ++k) {
    const PhysicalKey& pk = kPhysicalKeys[k];
    const bool flag = std::string(pk.key) == "cylinder.double_rod";
    s += "| `" + std::string(pk.key) + "` | " + pk.unit + " | " +
         (flag ? std::string("true\\|false") : cli::shortest(pk.min) + " to " + cli::shortest(pk.max)) +
         " | " + (pk.required ? std::string("(required)") : physical_value(defaults, k)) + " | " +
         pk.help + " |\n";
  }
  return s;
}

}  // namespace aquaservo::plant_sim
