#include "design_flags.h"

#include <iostream>

#include "aquaservo/params/field_table.h"
#include "aquaservo/params/validate.h"
#include "aquaservo/plant_sim/param_file.h"

namespace aquaservo::aquasim {

cli::Flag params_flag(ParamFlags& p) {
  return cli::text("--params", "FILE", p.file, "a parameter file (key = value lines)",
                   "axis parameters: plant, limits, sensor, valve, design (see aquasim params)",
                   [&p](const cli::Flag& self, const std::string& v) {
                     // Read once: the file may be a pipe.
                     const plant_sim::ParamFileResult r = plant_sim::read_param_file(v);
                     if (!r.ok) throw cli::UsageError(self.name + ": " + r.error);
                     for (const std::string& w : r.warnings) std::cerr << "warning: " << w << "\n";
                     p.from_file = r.params;
                     p.physical = r.physical;
                     p.file_fnv1a64 = r.fnv1a64;
                     p.file_bytes = r.bytes;
                   })
      .defaults_to("the compiled-in defaults");
}

cli::Flag field_flag(std::string name, std::string value, const char* key, ParamFlags& p,
                     std::string help) {
  const std::size_t i = params::find_field(key);
  const params::Field& f = params::kFields[i];
  cli::Flag flag =
      f.kind == params::Kind::kChoice
          ? cli::choice(std::move(name), p.flagged.*(f.index),
                        std::vector<std::string>(f.choices.names, f.choices.names + f.choices.count),
                        std::move(help))
          : cli::number(std::move(name), std::move(value), std::string(f.unit) == "-" ? "" : f.unit,
                        p.flagged.*(f.real), f.min, f.max, std::move(help));
  return std::move(flag).also([&p, i] { p.given.push_back(i); });
}

params::ParamSet ParamFlags::resolve() const {
  params::ParamSet set = file.empty() ? params::kDefaults : from_file;
  for (const std::size_t i : given)
    params::set(set, params::kFields[i], params::get(flagged, params::kFields[i]));
  const params::ParamError e = params::validate(set);
  if (!e.ok())
    throw cli::UsageError(std::string(params::kFields[e.field].key) + ": " + params::describe(e.code));
  return set;
}

}  // namespace aquaservo::aquasim
