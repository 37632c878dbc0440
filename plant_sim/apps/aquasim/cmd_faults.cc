// `aquasim faults --out DIR`: the fault campaign (every fault kind, at
// kCampaignTimesS into the short and the long step) as fault_campaign.md,
// fault_campaign.json and fault_campaign.svg, plus the supervisor's state
// diagram supervisor_states.svg. Exit 1 if any injected fault was missed.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "aquaservo/cli/output.h"
#include "aquaservo/plant_sim/fault_campaign.h"
#include "aquaservo/plant_sim/sil_run.h"
#include "aquaservo/plant_sim/state_diagram.h"
#include "aquaservo/plant_sim/svg.h"
#include "commands.h"

namespace aquaservo::aquasim {

using namespace cli;

namespace {

// Position after the injection at 0.1 s, both steps, one panel per kind,
// the detection tick marked.
std::string campaign_figure(const std::vector<plant_sim::FaultOutcome>& results) {
  std::vector<plant_sim::Panel> panels;
  for (plant_sim::FaultKind k : plant_sim::kAllFaultKinds) {
    plant_sim::Panel p;
    p.title = std::string(plant_sim::fault_name(k)) + " at 0.1 s";
    p.x_label = "t - t_inject [ms]";
    p.y_label = "x1 - x1(inject) [mm]";
    p.x_min = -10;
    p.x_max = 150;
    for (plant_sim::Scenario s : {plant_sim::Scenario::kShort, plant_sim::Scenario::kLong}) {
      const plant_sim::RunSpec spec = plant_sim::campaign_spec(k, s, 0.1);
      const plant_sim::Trace t = plant_sim::run_sil(spec);
      const std::int64_t k0 = spec.faults[0].tick();
      const double x0 = t.rows.at(static_cast<std::size_t>(k0)).x[0];
      const bool longer = s == plant_sim::Scenario::kLong;
      plant_sim::Series pos;
      pos.label = longer ? "long step" : "short step";
      pos.color = longer ? "#d62728" : "#1f77b4";
      for (std::int64_t i = k0 - 10; i <= k0 + 150 && i < static_cast<std::int64_t>(t.rows.size()); ++i) {
        pos.x.push_back(static_cast<double>(i - k0));
        pos.y.push_back((t.rows[static_cast<std::size_t>(i)].x[0] - x0) * 1e3);
      }
      p.series.push_back(pos);
      for (const auto& o : results) {
        if (o.kind != k || o.scenario != s || std::fabs(o.t_s - 0.1) > 1e-9 || !o.detected) continue;
        const double at = static_cast<double>(o.observable_tick - o.inject_tick + o.latency_ticks);
        plant_sim::Series mark;
        mark.label = "detected";
        mark.x = {at, at};
        mark.y = {-1.0, 1.0};
        mark.color = pos.color;
        mark.dashed = true;
        mark.legend = false;
        p.series.push_back(mark);
      }
    }
    panels.push_back(p);
  }
  return plant_sim::render_svg(
      "Fault campaign: position after each injection (dashed: detection)\n"
      "supervised SIL, default monitors, sensor noise 2 um, injection at 0.1 s",
      panels, 1100, 220, 3);
}

}  // namespace

Command faults_command(FaultsOptions& o) {
  return {"aquasim faults",
          "the fault campaign: every fault kind injected into the short and long step; table, JSON, figure", {
      text("--out", "DIR", o.out_dir, "a directory (created with its parents if missing)",
           "where fault_campaign.{md,json,svg} and supervisor_states.svg are written").needed(),
  }, "Injection times 0.02, 0.1, 0.2, 0.28 s; the master commands the start position again at 0.3 s.\n"
     "Exit 1 when an injected fault was not detected or the position left the stroke."};
}

int cmd_faults(int argc, char** argv) {
  FaultsOptions o;
  if (!parse(faults_command(o), argc, argv)) return 0;
  const std::string& dir = o.out_dir;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw UsageError("--out: cannot create directory '" + dir + "': " +
                     (ec ? ec.message() : std::string("a file of that name exists")));
  const char* names[] = {"fault_campaign.md", "fault_campaign.json", "fault_campaign.svg",
                         "supervisor_states.svg"};
  for (const char* n : names) require_creatable("--out", dir + "/" + n);

  const std::vector<plant_sim::FaultOutcome> r = plant_sim::run_fault_campaign();
  std::ostringstream md, json;
  plant_sim::write_campaign_markdown(md, r);
  plant_sim::write_campaign_json(json, r);
  write_output("--out", dir + "/fault_campaign.md", md.str());
  write_output("--out", dir + "/fault_campaign.json", json.str());
  write_output("--out", dir + "/fault_campaign.svg", campaign_figure(r));
  write_output("--out", dir + "/supervisor_states.svg", plant_sim::supervisor_state_diagram_svg());
  int missed = 0;
  for (const auto& x : r) missed += (!x.detected || !x.inside_stroke || x.early_alarm) ? 1 : 0;
  std::printf("fault campaign: %zu runs, %d missed or outside the stroke; written to %s\n", r.size(), missed,
              dir.c_str());
  return missed == 0 ? 0 : 1;
}

}  // namespace aquaservo::aquasim
