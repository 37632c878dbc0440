#include "design_flags.h"

#include "aquaservo/params/field_table.h"
#include "aquaservo/params/validate.h"
#include "aquaservo/plant_sim/param_file.h"

namespace aquaservo::aquasim {

using namespace cli;

namespace {

// Parses the value of a flag bound to a real field, with that field's range.
double field_number(const std::string& flag, const std::string& text, const char* key) {
  const params::Field& f = params::kFields[params::find_field(key)];
  return parse_number(flag, text, f.min, f.max, f.unit);
}

// Parses the value of a flag bound to a choice field.
double field_choice(const std::string& flag, const std::string& text, const char* key) {
  const params::Field& f = params::kFields[params::find_field(key)];
  std::vector<std::string> names(f.choices.names, f.choices.names + f.choices.count);
  return parse_choice(flag, text, names);
}

}  // namespace

void ParamFlags::override_field(const char* key, double v) {
  set.emplace_back(params::find_field(key), v);
}

bool ParamFlags::take(const std::string& f, Args& args) {
  if (f == "--params") {
    file = args.value(f);
    return true;
  }
  const char* key = f == "--kp"          ? "design.kp_v_per_m"
                    : f == "--pf"        ? "design.differentiator_bandwidth_rad_s"
                    : f == "--design"    ? "design.feedback"
                    : f == "--estimator" ? "design.estimator"
                                         : nullptr;
  if (key == nullptr) return false;
  const params::Field& field = params::kFields[params::find_field(key)];
  const std::string text = args.value(f);
  override_field(key, field.kind == params::Kind::kChoice ? field_choice(f, text, key)
                                                          : field_number(f, text, key));
  return true;
}

params::ParamSet ParamFlags::resolve() const {
  params::ParamSet p = params::kDefaults;
  if (!file.empty()) {
    const plant_sim::ParamFileResult r = plant_sim::read_param_file(file);
    if (!r.ok) throw UsageError("--params: " + r.error);
    p = r.params;
  }
  for (const auto& [field, v] : set) params::set(p, params::kFields[field], v);
  const params::ParamError e = params::validate(p);
  if (!e.ok())
    throw UsageError(std::string(params::kFields[e.field].key) + ": " + params::describe(e.code));
  return p;
}

bool PlantScaleFlags::take(const std::string& f, Args& args) {
  if (f == "--wn-scale") wn = parse_number(f, args.value(f), 0.5, 2.0, "(multiplier of wn)");
  else if (f == "--kqa-scale") kqa = parse_number(f, args.value(f), 0.5, 2.0, "(multiplier of Kqa)");
  else if (f == "--delta-scale")
    delta = parse_number(f, args.value(f), 0.1, 10.0, "(multiplier of the damping ratio)");
  else return false;
  return true;
}

}  // namespace aquaservo::aquasim
