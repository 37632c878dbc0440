// Parameter files (plant_sim/param_file.h): the default file reads back to
// the identical set and design; every field's range error through the
// text path names the line and the accepted range; unknown keys,
// duplicates, malformed lines and cross-field errors.
#include <cstddef>
#include <cstring>
#include <string>

#include "aquaservo/params/design_check.h"
#include "aquaservo/plant_sim/param_file.h"
#include "check.h"

using namespace aquaservo;

namespace {

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// Field-by-field bitwise equality (memcmp of the struct would compare padding).
bool same_set(const params::ParamSet& a, const params::ParamSet& b) {
  for (const auto& f : params::kFields) {
    const double x = params::get(a, f), y = params::get(b, f);
    if (std::memcmp(&x, &y, sizeof x) != 0) return false;
  }
  return true;
}

// Bitwise equality of two design checks' tables and poles.
bool same_design(const params::DesignCheck& a, const params::DesignCheck& b) {
  return a.code == b.code && a.tables.ok == b.tables.ok &&
         std::memcmp(&a.tables, &b.tables, offsetof(core::DesignTables, ok)) == 0 &&
         std::memcmp(&a.k_used, &b.k_used, sizeof a.k_used) == 0 &&
         std::memcmp(a.loop_z.z, b.loop_z.z, sizeof a.loop_z.z) == 0 &&
         std::memcmp(a.observer_z.z, b.observer_z.z, sizeof a.observer_z.z) == 0;
}

void test_round_trip() {
  const std::string text = plant_sim::format_param_file(params::kDefaults);
  const auto r = plant_sim::parse_param_text(text, "defaults");
  CHECK(r.ok);
  CHECK(same_set(r.params, params::kDefaults));
  CHECK(same_design(params::check_design(r.params), params::check_design(params::kDefaults)));
  // A set with awkward values (not short decimals) survives too.
  params::ParamSet p = params::kDefaults;
  p.plant_kqa_m_per_s_per_v = 0.0123456789012345678;
  p.plant_wn_rad_s = 1.0 / 3.0 * 500.0;
  p.plant_damping = 0.1 + 1e-16;
  p.design_kp_v_per_m = 2718.2818284590452;
  p.design_estimator = 2;
  p.design_feedback = 1;
  p.valve_sign = -1.0;
  p.sensor_kind = 2;
  p.design_observer_pole3_rad_s = -1234.5678901234567;
  // Doubles that are also exactly floats (a float widened, a power of two)
  // are written as doubles too, not as the float's shorter text.
  p.sensor_m_per_count = 0.5 / 1073741824.0;
  p.sensor_noise_std_m = static_cast<double>(2e-6f);
  const auto r2 = plant_sim::parse_param_text(plant_sim::format_param_file(p), "odd");
  CHECK(r2.ok);
  CHECK(same_set(r2.params, p));
  CHECK(same_design(params::check_design(r2.params), params::check_design(p)));
  // The pinned keys appear literally.
  CHECK(contains(text, "\nplant.kqa_m_per_s_per_v = 0.01\n"));
  CHECK(contains(text, "\nplant.wn_rad_s = 180\n"));
  CHECK(contains(text, "\nplant.damping = 0.1\n"));
}

// Each field, set out of range in a file, is refused on its line with the
// accepted range in the message.
void test_every_field_error() {
  for (std::size_t i = 0; i < params::kFieldCount; ++i) {
    const params::Field& f = params::kFields[i];
    std::string bad;
    switch (f.kind) {
      case params::Kind::kReal: bad = std::to_string(f.max + (f.max - f.min) * 0.5 + 1.0); break;
      case params::Kind::kChoice: bad = "nonesuch"; break;
      case params::Kind::kSign: bad = "0"; break;
    }
    const std::string text = "# comment line\n\n" + std::string(f.key) + " = " + bad + "\n";
    const auto r = plant_sim::parse_param_text(text, "f.txt");
    CHECK(!r.ok);
    const std::string want = "f.txt:3: " + std::string(f.key);
    if (!contains(r.error, want) || !contains(r.error, plant_sim::accepted_range(i)) ||
        contains(r.error, "\n")) {
      std::fprintf(stderr, "field %s: '%s'\n", f.key, r.error.c_str());
      CHECK(false);
    }
    // Not a number at all.
    const auto r2 = plant_sim::parse_param_text(std::string(f.key) + " = 1.5x\n", "g");
    CHECK(!r2.ok && contains(r2.error, "g:1: ") && contains(r2.error, plant_sim::accepted_range(i)));
  }
  // The range text of a real field reads as expected.
  CHECK(plant_sim::accepted_range(params::find_field("plant.wn_rad_s")) == "10 to 2000 rad/s");
  CHECK(plant_sim::accepted_range(params::find_field("design.estimator")) ==
        "measured|observer|differentiator");
  CHECK(plant_sim::accepted_range(params::find_field("valve.sign")) == "-1 or +1");
}

void test_line_errors() {
  auto r = plant_sim::parse_param_text("plant.wn_rad_s = 200\nplant.speed = 3\n", "a");
  CHECK(!r.ok && contains(r.error, "a:2: unknown key 'plant.speed'"));
  r = plant_sim::parse_param_text("plant.wn_rad_s = 200\n  # x\nplant.wn_rad_s = 210 # again\n", "a");
  CHECK(!r.ok && contains(r.error, "a:3: duplicate key 'plant.wn_rad_s' (first set on line 1)"));
  r = plant_sim::parse_param_text("plant.wn_rad_s 200\n", "a");
  CHECK(!r.ok && contains(r.error, "a:1: expected 'key = value'"));
  r = plant_sim::parse_param_text("plant.wn_rad_s =\n", "a");
  CHECK(!r.ok && contains(r.error, "a:1: plant.wn_rad_s"));
  r = plant_sim::parse_param_text("plant.wn_rad_s = nan\n", "a");
  CHECK(!r.ok && contains(r.error, "a:1:"));
  r = plant_sim::parse_param_text("plant.wn_rad_s = 1e999\n", "a");
  CHECK(!r.ok && contains(r.error, "a:1:"));
  // Cross-field: named with the line of the field the rule reports.
  r = plant_sim::parse_param_text("stroke.max_m = 0.3\nlimits.soft_max_m = 0.4\n", "a");
  CHECK(!r.ok && contains(r.error, "limits.soft_min_m") && contains(r.error, "soft_max_m <= stroke.max_m"));
  // Comments, blank lines, spaces and CRLF are fine; unset keys keep defaults.
  r = plant_sim::parse_param_text("  plant.wn_rad_s=250   # identified\r\n\r\n#only\nvalve.sign = -1\n", "a");
  CHECK(r.ok && r.params.plant_wn_rad_s == 250.0 && r.params.valve_sign == -1.0 &&
        r.params.plant_damping == 0.1);
  r = plant_sim::read_param_file("/nonexistent/dir/p.txt");
  CHECK(!r.ok && contains(r.error, "/nonexistent/dir/p.txt: cannot open"));
}

}  // namespace

int main() {
  test_round_trip();
  test_every_field_error();
  test_line_errors();
  return aquaservo::test::finish("test_param_file");
}
