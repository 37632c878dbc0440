// The fault campaign: every fault kind, injected at a spread of times into
// the short and the long step, each run supervised with the default
// monitors; and the fault-free sweep that shows the monitors raise no false
// alarm. Host-only.
#pragma once

#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "aquaservo/plant_sim/fault_spec.h"
#include "aquaservo/plant_sim/noise.h"
#include "aquaservo/plant_sim/scenario.h"
#include "aquaservo/plant_sim/trace.h"
#include "aquaservo/supervisor/monitor_config.h"

namespace aquaservo::plant_sim {

/// Injection times of the campaign, seconds: during the long step's
/// saturated travel (20, 100 ms), its approach (200 ms), and at rest just
/// before the master commands the way back (280 ms).
inline constexpr double kCampaignTimesS[] = {0.02, 0.1, 0.2, 0.28};

/// Tick at which the campaign's master commands the start position again,
/// so that a fault injected at rest (a jam, a reversed valve) meets a move.
inline constexpr std::int64_t kCampaignReturnTick = 300;

/// Sensor noise of every campaign run, metres: a magnetostrictive
/// transducer's few-micrometre jitter, so that a frozen code is visible
/// even at rest.
inline constexpr double kCampaignNoiseM = 2.0e-6;

/// Rows after the injection each campaign run lasts.
inline constexpr std::int64_t kCampaignTailTicks = 300;

/// Total rows of a campaign run: the return move plus kCampaignTailTicks.
inline constexpr std::int64_t kCampaignTicks = 600;

/// Outcome of one injected run.
struct FaultOutcome {
  FaultKind kind;
  Scenario scenario;
  double t_s;                    ///< injection time
  std::int64_t inject_tick;      ///< first tick the fault acts
  bool detected;                 ///< a fault was taken at or after inject_tick
  std::int64_t observable_tick;  ///< first tick the fault can be seen (valve-stuck: the written code moves off the frozen one; jam and reversed valve injected at rest: the return move)
  std::int64_t latency_ticks;    ///< detection tick - observable_tick (-1 if not detected)
  std::uint8_t fault_code;       ///< supervisor::FaultCode taken first
  std::uint8_t reaction;         ///< supervisor::Reaction of that fault
  std::uint8_t final_state;      ///< supervisor::DeviceState at the end
  bool early_alarm;              ///< a fault was taken before the injection (a false alarm)
  double max_excursion_m;        ///< max |x1 - x1(inject)| after injection
  bool inside_stroke;            ///< x1 stayed in [0, 0.5] m for the whole run
};

/// Name of a supervisor::DeviceState wire value ("FAULT_DISABLED").
const char* device_state_name(std::uint8_t state);

/// Name of a fault-history code: a supervisor::FaultCode wire value
/// ("position-range") or a boot entry 0x40..0x44 ("watchdog-reset",
/// "brown-out-reset", "power-on-reset", "pin-or-software-reset",
/// "backup-clock"); "?" for any other value.
const char* fault_code_name(std::uint8_t code);

/// One line for a supervised run: every fault taken (tick, code) and the
/// state at the end.
void print_supervision(std::ostream& out, const Trace& trace);

/// The same as a JSON object: {"faults": [{"tick", "code", "name"}, ...],
/// "final_state": "ACTIVE"} (aquasim run --json, key "supervisor").
std::string supervision_json(const Trace& trace);

/// The default monitors for a sensor of noise std dev noise_m behind the
/// controller configuration controller: the innovation scale of its
/// observer (the Kalman design's S, or the pole-placement observer's S
/// for noise_m), with the model-error floor.
supervisor::SupervisorConfig supervisor_config_for(const core::ControllerConfig& controller, double noise_m);

/// The noise std dev a run's sensor is declared to the supervisor with,
/// metres: its noise (design_noise_std_m) with its resolution's
/// quantisation q / sqrt(12) (the analog input's q divided by
/// sqrt(conversions) when its converter noise dithers the sum).
double declared_noise_m(const ConverterOptions& sensor);

/// The same for the run's sensor: declared_noise_m() declared to the supervisor.
supervisor::SupervisorConfig supervisor_config_for(const core::ControllerConfig& controller,
                                                   const ConverterOptions& sensor);

/// The spec of one campaign run (what `aquasim run --fault` would do).
RunSpec campaign_spec(FaultKind k, Scenario s, double t_s);

/// Evaluates a supervised trace of spec (one injection).
FaultOutcome evaluate_fault_run(const RunSpec& spec, const Trace& trace);

/// Runs the whole campaign: kinds x scenarios x kCampaignTimesS.
std::vector<FaultOutcome> run_fault_campaign();

/// Writes the campaign as a Markdown table / as JSON.
void write_campaign_markdown(std::ostream& out, const std::vector<FaultOutcome>& r);
void write_campaign_json(std::ostream& out, const std::vector<FaultOutcome>& r);

/// One fault-free run of the no-false-alarm sweep, drawn from seed:
/// short or long step, wn, Kqa scale 0.8..1.2, delta 0.5..1.5, wn 0.8..1.2,
/// noise 0..10 um.
RunSpec false_alarm_spec(std::uint64_t seed);

/// Outcome of the sweep.
struct FalseAlarmSummary {
  std::uint64_t runs = 0;          ///< runs done
  std::uint64_t alarms = 0;        ///< runs that took any fault
  std::uint64_t first_alarm_seed = 0;  ///< seed of the first run with an alarm
  std::uint8_t first_alarm_code = 0;   ///< its fault code
  std::uint64_t refused = 0;           ///< runs refused before the run (the configuration cannot be supervised)
};

/// Runs seeds [first, first + n); progress(i) after each run (may be empty).
FalseAlarmSummary run_false_alarm_sweep(std::uint64_t first, std::uint64_t n,
                                        const std::function<void(std::uint64_t)>& progress);

/// The same over the runs spec_of(seed) draws (alarm_grid.h).
FalseAlarmSummary run_false_alarm_sweep(std::uint64_t first, std::uint64_t n,
                                        const std::function<void(std::uint64_t)>& progress,
                                        const std::function<RunSpec(std::uint64_t)>& spec_of);

/// An index 0..n-1 drawn uniformly from draw (the sweeps' choices).
int draw_index(GaussianNoise& draw, int n);

}  // namespace aquaservo::plant_sim
