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
#include "fault_figure.h"

namespace aquaservo::aquasim {

using namespace cli;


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
  write_output("--out", dir + "/fault_campaign.svg", plant_sim::render_svg(campaign_figure(r)));
  write_output("--out", dir + "/supervisor_states.svg", plant_sim::supervisor_state_diagram_svg());
  int missed = 0;
  for (const auto& x : r) missed += (!x.detected || !x.inside_stroke || x.early_alarm) ? 1 : 0;
  std::printf("fault campaign: %zu runs, %d missed or outside the stroke; written to %s\n", r.size(), missed,
              dir.c_str());
  return missed == 0 ? 0 : 1;
}

}  // namespace aquaservo::aquasim
