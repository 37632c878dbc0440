// `aquasim virtual-axis`: the target application (firmware/app's
// FirmwareApp, the code a board runs) on the host, against the plant
// simulator, serving the board link on a pseudo-terminal. To a master it
// is a board on a serial port with its own 1 kHz ticks: every
// `aquasim board ... --serial PTY` action works on it unchanged.
//
// The firmware side is hal/virtual_axis (VirtualAxisBoard, FileParamFlash);
// this shell makes the plant, the pty and the flash file, and decides when
// each tick runs (virtual_axis_shell.h). docs/target.md, "The virtual axis".
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <set>
#include <string>

#include "aquaservo/app/firmware_app.h"
#include "aquaservo/hal/file_param_flash.h"
#include "aquaservo/hal/virtual_axis_board.h"
#include "aquaservo/params/storage.h"
#include "aquaservo/plant_sim/fault_spec.h"
#include "aquaservo/plant_sim/plant_factory.h"
#include "aquaservo/plant_sim/sensors.h"
#include "aquaservo/realtime/rt_setup.h"
#include "commands.h"
#include "run_options.h"
#include "target_flags.h"
#include "virtual_axis_options.h"
#include "virtual_axis_shell.h"

namespace aquaservo::aquasim {
namespace {

using App = app::FirmwareApp<hal::VirtualAxisBoard, hal::FileParamFlash>;
App* g_app = nullptr;  // set before the first tick; the tick entry's target

// The flags of `aquasim run` that describe the plant side, by name.
const std::set<std::string> kPlantFlags = {
    "--params", "--plant", "--wn-scale", "--kqa-scale", "--delta-scale", "--seed", "--dac-bits",
    "--fault", "--noise-std", "--adc-bits", "--sensor", "--oversampling", "--adc-noise-lsb",
    "--ssi-bits", "--ssi-code", "--ssi-resolution", "--ssi-latency"};

cli::Flag speed_flag(double& speed) {
  cli::Flag f;
  f.name = "--speed";
  f.value = "N|max";
  f.unit = "x real time";
  f.fallback = "1";
  f.accepts = "a number in [0.01, 1000], or max";
  f.help = "ticks at N kHz of wall time (1: real time), or max: as fast as the CPU runs them";
  f.kind = cli::Kind::kText;
  f.apply = [&speed](const cli::Flag& self, const std::string& v) {
    if (v == "max") {
      speed = 0.0;
      return;
    }
    const std::optional<double> x = cli::decimal(v);
    if (!x || *x < 0.01 || *x > 1000.0) cli::refuse(self, v);
    speed = *x;
  };
  return f;
}


// The status line: state, position, setpoint, faults held.
std::string status_text(const App& app, std::int64_t tick) {
  char line[200];
  std::snprintf(line, sizeof line, "tick %lld (%.1f s)  %-14s position %.6f m  setpoint %.6f m  faults %zu",
                static_cast<long long>(tick), static_cast<double>(tick) * core::kControlPeriodS,
                state_name(app.status_word()), static_cast<double>(app.loop().last_measurement().position_m),
                static_cast<double>(app.loop().setpoint()), app.loop().supervisor().history().size());
  return line;
}

// The --image axis: the same shell around the QEMU image (no flash file:
// the image's parameter flash is its emulated region, lost with QEMU).
int image_axis(const VirtualAxisOptions& o, plant_sim::PlantModel& plant, plant_sim::FaultInjector& faults,
               const plant_sim::ConverterOptions& conv, const VirtualPty& pty, LinkSymlink& link,
               ControlFile& control) {
  std::printf("virtual axis (QEMU image %s) on %s%s%s\n", o.image.c_str(), pty.path().c_str(),
              o.link_path.empty() ? "" : " (link ", o.link_path.empty() ? "" : (o.link_path + ")").c_str());
  std::fflush(stdout);
  const Pacer pacer(o.speed);
  Lateness late;
  std::string err;
  const auto end_tick = static_cast<std::int64_t>(std::llround(o.duration_s / core::kControlPeriodS));
  const std::int64_t ticks = run_image_axis(o.image, plant, faults, conv, pty.fd(), pacer, late, control, end_tick, err);
  link.remove();
  if (!err.empty()) {
    std::fprintf(stderr, "aquasim virtual-axis: %s\n", err.c_str());
    return 1;
  }
  std::printf("virtual axis stopped at tick %lld: QEMU stopped\n", static_cast<long long>(ticks));
  return 0;
}

}  // namespace

cli::Command virtual_axis_command(VirtualAxisOptions& o) {
  std::vector<cli::Flag> flags;
  for (cli::Flag& f : run_command(o.run).flags) {
    if (kPlantFlags.count(f.name) == 0) continue;
    if (f.name == "--params") f.help = "the simulated axis's plant, valve, stroke and sensor (not the board's set)";
    if (f.name == "--fault")
      f.help = "plant-side fault at T_S seconds of axis time after start (repeatable); while running: --control";
    flags.push_back(std::move(f));
  }
  flags.push_back(speed_flag(o.speed));
  flags.push_back(cli::number("--position", "M", "m", o.position_m, 0.0, 0.5, "piston position at start, at rest"));
  flags.push_back(cli::number("--duration", "S", "s", o.duration_s, 0.0, 86400.0,
                              "stop cleanly after this much axis time (0: run until SIGINT/SIGTERM)"));
  flags.push_back(cli::output("--link", o.link_path, "also serve the pty as a symlink at this path (removed at exit)"));
  flags.push_back(cli::text("--flash", "FILE", o.flash_path, "a flash image file (created erased if missing)",
                            "the board's parameter flash (A/B slots, CRC-32); without it: in memory, lost at exit"));
  flags.push_back(cli::integer("--flash-erase-ms", "MS", "ms", o.flash_erase_ms, 0, 2000,
                               "modelled sector erase time (the tick waits, as on a board)"));
  flags.push_back(cli::integer("--flash-word-us", "US", "us", o.flash_word_us, 0, 100000,
                               "modelled time to program one flash word"));
  flags.push_back(cli::text("--control", "FILE", o.control_path, "a file (created if missing)",
                            "append KIND[:PARAM] lines to inject a plant-side fault at the next tick"));
  flags.push_back(cli::integer("--priority", "P", "", o.priority, 0, 99,
                               "SCHED_FIFO priority of the tick thread when paced at --speed <= 10 (0: none)"));
  flags.push_back(pil_flag(o.image, "run the firmware on this QEMU image (plant on the host) instead of on the host"));
  flags.back().name = "--image";
  flags.push_back(cli::option("--lateness", o.lateness,
                              "at exit, print the ticks' lateness against the wall clock (p50, p99, max)"));
  return {"aquasim virtual-axis",
          "the firmware application against the plant simulator, as a board on a pseudo-terminal",
          std::move(flags),
          "Prints the pty's path (`virtual axis on /dev/pts/N`); open it as a serial port:\n"
          "  aquasim board status faults --serial /dev/pts/N\n"
          "The board boots as a board does: parameter set from --flash (else defaults), loop not\n"
          "configured until params-apply; own ticks at 1 kHz of axis time, paced by --speed.\n"
          "Link mode (`aquasim run --serial PTY`) as on a board: its own ticks stop for good, the valve\n"
          "stays off, the ticks come from the host's frames; restart the axis to leave it.\n"
          "SIGINT/SIGTERM: valve off, flash file closed consistent, pty and --link removed, exit 0.\n"
          "On a terminal one status line (state, position, setpoint, faults), else quiet.\n"};
}

int cmd_virtual_axis(int argc, char** argv) {
  VirtualAxisOptions o;
  if (!cli::parse(virtual_axis_command(o), argc, argv)) return 0;
  o.run.duration_s = 60.0;  // --fault's T_S range; the axis itself has no end
  finish_run_options(o.run);
  plant_sim::RunSpec& spec = o.run.spec;
  const plant_sim::ConverterOptions conv = spec.converters;
  std::unique_ptr<plant_sim::PlantModel> plant = plant_sim::make_plant(spec);
  plant->reset_at_rest(o.position_m);
  plant_sim::FaultInjector faults(spec.faults, plant_sim::adc_scale_for(conv), spec.fault_seed);

  if (!o.image.empty() && !o.flash_path.empty())
    throw cli::UsageError("--flash: with --image the parameter flash is the QEMU image's emulated region");
  std::string err;
  if (!o.flash_path.empty() && !hal::FileParamFlash::attach(o.flash_path, err))
    throw cli::UsageError("--flash: " + err);
  hal::FileParamFlash::set_times(static_cast<std::uint32_t>(o.flash_erase_ms),
                                 static_cast<std::uint32_t>(o.flash_word_us));
  ControlFile control;
  if (!control.open(o.control_path, err)) throw cli::UsageError(err);
  VirtualPty pty;
  if (!pty.open(err)) {
    std::fprintf(stderr, "aquasim virtual-axis: %s\n", err.c_str());
    return 1;
  }
  LinkSymlink link;
  if (!o.link_path.empty() && !link.make(pty.path(), o.link_path, err)) throw cli::UsageError(err);
  install_stop_signals();

  if (!o.image.empty()) return image_axis(o, *plant, faults, conv, pty, link, control);
  hal::VirtualAxisBoard board(*plant, conv, faults, pty.fd());
  board.init();
  App app(board);
  g_app = &app;
  app.start();
  const bool tty = ::isatty(STDOUT_FILENO) == 1;
  std::printf("virtual axis on %s%s%s; parameter set: %s\n", pty.path().c_str(),
              o.link_path.empty() ? "" : " (link ", o.link_path.empty() ? "" : (o.link_path + ")").c_str(),
              app.params().source() == params::Source::kDefaults ? "defaults" : "from the flash");
  std::fflush(stdout);

  // Close to real time the ticks run SCHED_FIFO with locked memory (as
  // aquabench jitter): a loaded host otherwise wakes them milliseconds
  // late. Faster or unpaced, they would only take a CPU from the rest.
  realtime::RtStatus rt;
  if (o.priority > 0 && o.speed > 0.0 && o.speed <= 10.0) {
    rt = realtime::enter_realtime({o.priority, -1});
    for (const std::string& w : rt.warnings) std::fprintf(stderr, "aquasim virtual-axis: %s\n", w.c_str());
  }
  const Pacer pacer(o.speed);
  Lateness late;
  const auto end_tick = static_cast<std::int64_t>(std::llround(o.duration_s / core::kControlPeriodS));
  std::int64_t tick = 0, next_status_ns = 0;
  while (!stop_requested() && (end_tick == 0 || tick < end_tick)) {
    app.poll();
    if (board.link_mode()) {  // the host's frames tick the application now
      Pacer::wait_input(pty.fd());
      continue;
    }
    if (pacer.paced() && !pacer.wait(tick, pty.fd())) continue;
    if (pacer.paced()) late.add(Pacer::now_ns() - pacer.due_ns(tick));
    board.begin_tick();
    hal::aquaservo_on_tick();
    board.end_tick();
    ++tick;
    if (tick % 10 == 0)
      for (const std::string& note : control.poll(tick, faults)) std::fprintf(stderr, "%s\n", note.c_str());
    if (tty && tick % 50 == 0 && Pacer::now_ns() >= next_status_ns) {
      next_status_ns = Pacer::now_ns() + 250000000;
      std::printf("\r%s ", status_text(app, tick).c_str());
      std::fflush(stdout);
    }
  }
  // Stop at a tick boundary: no request is half done, no store in progress.
  board.force_valve_off();
  hal::FileParamFlash::detach();
  link.remove();
  realtime::leave_realtime(rt);
  if (tty) std::printf("\n");
  std::printf("virtual axis stopped at tick %lld: valve disabled%s\n", static_cast<long long>(tick),
              o.flash_path.empty() ? "" : (", flash " + o.flash_path + " closed").c_str());
  if (o.lateness)
    std::printf("tick lateness over %llu paced ticks: p50 %.0f us, p99 %.0f us, p99.9 %.0f us, max %.0f us\n",
                static_cast<unsigned long long>(late.count()), late.quantile_us(0.5), late.quantile_us(0.99),
                late.quantile_us(0.999), late.max_us());
  g_app = nullptr;
  return 0;
}

}  // namespace aquaservo::aquasim

// The tick entry of the application (hal/board_concept.h): the shell's
// tick calls it, as a board's sampling interrupt does.
extern "C" void aquaservo_on_tick() {
  if (aquaservo::aquasim::g_app != nullptr) aquaservo::aquasim::g_app->tick();
}
