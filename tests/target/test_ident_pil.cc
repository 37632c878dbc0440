// The identification experiment on the QEMU image over the link
// (run_identification_pil: the board's IdentService under its supervisor,
// the plant here in lockstep) against the SIL run (run_identification):
// the trace CSV is the same byte for byte, with 5 um of seeded sensor
// noise, on the nonlinear plant and for a run the stop window ends; the
// output-error fit on the board's trace recovers the linear plant within
// 1 %; settings the host accepts but the board's soft limits do not are
// refused with the board's reason, and nothing runs.
//
// usage: test_ident_pil IMAGE.elf
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "aquaservo/plant_sim/identify_fit.h"
#include "aquaservo/plant_sim/identify_pil.h"
#include "aquaservo/plant_sim/identify_run.h"
#include "check.h"

namespace {

using namespace aquaservo;
using plant_sim::IdentRunSpec;
using plant_sim::PilLink;

std::string csv_of(const plant_sim::Trace& t) {
  std::ostringstream s;
  plant_sim::write_csv(s, t);
  return s.str();
}

// Runs spec both ways; returns the PIL result after checking the CSVs and
// the final states are identical.
plant_sim::IdentPilResult compare(const char* what, const IdentRunSpec& spec, const PilLink& link) {
  ident::IdentState sil_state{};
  const plant_sim::Trace sil = plant_sim::run_identification(spec, &sil_state);
  plant_sim::IdentPilResult pil = plant_sim::run_identification_pil(spec, link);
  if (!pil.ok) std::fprintf(stderr, "%s: %s\n", what, pil.error.c_str());
  CHECK(pil.ok);
  if (!pil.ok) return pil;
  const std::string a = csv_of(sil), b = csv_of(pil.trace);
  std::size_t first = 0;
  while (first < a.size() && first < b.size() && a[first] == b[first]) ++first;
  std::printf("%s: %zu rows, CSV %zu bytes, %s; board phase %u after %u ticks, fault %u\n", what,
              pil.trace.rows.size(), b.size(), a == b ? "identical to SIL" : "DIFFERENT from SIL",
              static_cast<unsigned>(pil.target.phase), pil.target.ticks, static_cast<unsigned>(pil.target.fault));
  if (a != b) std::printf("  first difference at byte %zu\n", first);
  CHECK(a == b);
  CHECK(pil.trace.rows.size() == spec.ident.duration_ticks + 1u);
  CHECK(pil.final_state == sil_state);
  return pil;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s IMAGE.elf\n", argv[0]);
    return 2;
  }
  PilLink link{PilLink::Kind::kQemu, argv[1]};
  link.reply_timeout_ms = 10000;  // a loaded 2-core host may starve QEMU for seconds

  // 1. The experiment: 2 s, 5 um noise (seed 1), linear plant;
  // the quick settings for a friction-free plant (1 V PRBS, one 1 V bias
  // level, as test_identification's).
  IdentRunSpec spec;
  spec.ident.amplitude_v = 1.0f;
  spec.ident.bias_v = 1.0f;
  spec.ident.bias_level_ratio = 1.0f;
  spec.ident.duration_ticks = 2000;
  spec.converters.noise_std_m = 5e-6;
  spec.converters.seed = 1;
  const plant_sim::IdentPilResult r = compare("linear, 2 s, 5 um", spec, link);
  CHECK(r.target.phase == protocol::IdentPhase::kDone && r.target.ticks == 2000 && r.target.fault == 0);
  if (r.ok) {
    std::vector<double> y, u;
    for (const plant_sim::TraceRow& row : r.trace.rows) {
      y.push_back(row.y_m);
      u.push_back(row.u_v);
    }
    const plant_sim::IdentFit f = plant_sim::identify(y, u, core::kControlPeriodS);
    CHECK(f.ok);
    // The model's plant: the paper's Kqa, wn, delta.
    const double e_kqa = f.plant.kqa_mps_per_v / 0.01 - 1.0, e_wn = f.plant.wn_rad_s / 180.0 - 1.0,
                 e_delta = f.plant.delta / 0.1 - 1.0;
    std::printf("  fit on the board's trace: Kqa %.7g (%+.3f %%), wn %.6g (%+.3f %%), delta %.6g (%+.3f %%)\n",
                f.plant.kqa_mps_per_v, 100 * e_kqa, f.plant.wn_rad_s, 100 * e_wn, f.plant.delta, 100 * e_delta);
    CHECK(std::fabs(e_kqa) < 0.01 && std::fabs(e_wn) < 0.01 && std::fabs(e_delta) < 0.01);
  }

  // 2. The nonlinear plant, 1.5 s of the default experiment (both bias levels).
  IdentRunSpec nl;
  nl.plant = plant_sim::PlantKind::kNonlinear;
  nl.ident.duration_ticks = 1500;
  compare("nonlinear, 1.5 s", nl, link);

  // 3. Stopped by the stop window: 5 V of bias for 1.5 s from 0.4 m.
  IdentRunSpec stop;
  stop.ident.hold_m = 0.4f;
  stop.ident.bias_v = 5.0f;
  stop.ident.bias_level_ratio = 1.0f;
  stop.ident.bias_half_ticks = 3000;
  stop.ident.duration_ticks = 1500;
  const plant_sim::IdentPilResult s = compare("stop window", stop, link);
  CHECK(s.final_state == ident::IdentState::kSoftLimit && s.target.phase == protocol::IdentPhase::kStopped);
  CHECK(s.target.ticks < 1500);

  // 4. A stop window beyond the board's soft limits (0.498 m): valid for
  // the experiment itself, refused by the board with its reason.
  IdentRunSpec wide;
  wide.ident.soft_max_m = 0.499f;
  wide.ident.duration_ticks = 2000;
  CHECK(ident::valid(wide.ident));
  const plant_sim::IdentPilResult w = plant_sim::run_identification_pil(wide, link);
  std::printf("wide stop window: %s\n", w.error.c_str());
  CHECK(!w.ok && w.refused && w.trace.rows.empty());
  CHECK(w.error.find("stop window not inside the board's soft limits") != std::string::npos);
  return test::finish("test_ident_pil");
}
