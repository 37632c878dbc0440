#include "fault_figure.h"

#include <algorithm>
#include <cmath>

#include "aquaservo/plant_sim/sil_run.h"

namespace aquaservo::aquasim {

// Position after the injection at 0.1 s, both steps, one panel per kind,
// the detection tick marked.
plant_sim::Figure campaign_figure(const std::vector<plant_sim::FaultOutcome>& results) {
  std::vector<plant_sim::Panel> panels;
  for (plant_sim::FaultKind k : plant_sim::kAllFaultKinds) {
    plant_sim::Panel p;
    p.title = std::string(plant_sim::fault_name(k)) + " at 0.1 s";
    p.x_label = "t - t_inject [ms]";
    p.y_label = "x1 - x1(inject) [mm]";
    // 150 ms after the injection, longer when a detection comes later (a
    // fault that becomes observable only once the loop needs the valve).
    std::int64_t end_ms = 150;
    for (const auto& o : results)
      if (o.kind == k && std::fabs(o.t_s - 0.1) < 1e-9 && o.detected)
        end_ms = std::max(end_ms, o.observable_tick - o.inject_tick + o.latency_ticks + 20);
    p.x_min = -10;
    p.x_max = static_cast<double>(end_ms);
    std::vector<plant_sim::Series> events, marks;
    // The long step first (solid), the short one dashed over it: where the
    // two coincide (load-jam freezes both at the injection) both stay visible.
    for (plant_sim::Scenario s : {plant_sim::Scenario::kLong, plant_sim::Scenario::kShort}) {
      const plant_sim::RunSpec spec = plant_sim::campaign_spec(k, s, 0.1);
      const plant_sim::Trace t = plant_sim::run_sil(spec);
      const std::int64_t k0 = spec.faults[0].tick();
      const double x0 = t.rows.at(static_cast<std::size_t>(k0)).x[0];
      const bool longer = s == plant_sim::Scenario::kLong;
      plant_sim::Series pos;
      pos.label = longer ? "long step" : "short step";
      pos.color = longer ? "#d62728" : "#1f77b4";
      pos.dashed = !longer;
      for (std::int64_t i = k0 - 10; i <= k0 + end_ms && i < static_cast<std::int64_t>(t.rows.size()); ++i) {
        pos.x.push_back(static_cast<double>(i - k0));
        pos.y.push_back((t.rows[static_cast<std::size_t>(i)].x[0] - x0) * 1e3);
      }
      for (const auto& o : results) {
        if (o.kind != k || o.scenario != s || std::fabs(o.t_s - 0.1) > 1e-9 || !o.detected) continue;
        const std::int64_t at = o.observable_tick - o.inject_tick + o.latency_ticks;
        // The detection tick across the whole panel, whatever its scale,
        // and a symbol on the step's own curve at that tick.
        plant_sim::Series line;
        line.label = pos.label + " detection";
        line.vertical = true;
        line.x = {static_cast<double>(at)};
        line.color = pos.color;
        line.dashed = !longer;  // two detections on one tick: the short's dashes over the long's line
        line.legend = false;
        events.push_back(line);
        plant_sim::Series mark;
        mark.label = pos.label + " detected";
        mark.line = false;
        mark.symbol = longer ? "o" : "s";
        mark.symbol_px = longer ? 7 : 4;  // the short step's small square on the long step's large dot
        mark.color = pos.color;
        mark.on_curve = pos.label;
        mark.legend = false;  // the subtitle says which symbol is which
        const std::size_t row = static_cast<std::size_t>(at + 10);
        if (row < pos.y.size()) {
          mark.x = {static_cast<double>(at)};
          mark.y = {pos.y[row]};
        }
        marks.push_back(mark);
      }
      p.series.push_back(pos);
    }
    // Events under the curves, detection symbols on top; long before short.
    p.series.insert(p.series.begin(), events.begin(), events.end());
    p.series.insert(p.series.end(), marks.begin(), marks.end());
    panels.push_back(p);
  }
  return {"fault_campaign.svg",
          "Fault campaign: position after each injection at 0.1 s, detection marked on each curve\n"
          "supervised SIL, default monitors, sensor noise 2 um; detection: a vertical line and a symbol on "
          "the curve (long step: dot, short step: square)",
          panels, {1100, 220, 3}};
}

}  // namespace aquaservo::aquasim
