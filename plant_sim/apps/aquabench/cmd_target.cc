// aquabench target. Method: the image's kBench request runs N control
// steps through an out-of-line call and N empty calls of the same shape,
// timed with the board's 25 MHz timer; under -icount shift=0 QEMU advances
// virtual time by exactly 1 ns per instruction, so (steps - empty) in ns
// divided by N is instructions per step, call overhead cancelled. The
// profiled step (generator + feedforward, as the loop runs it during a
// move) is timed the same way; its added cost is the difference to the
// plain step of the same estimator. The Cortex-M0 image (--m0-elf, QEMU
// microbit, 16 MHz timer) is measured the same way and reported beside;
// --census adds each image's whole supervised tick over closed-loop PIL
// runs (target_census.h).
#include "commands.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "aquaservo/cli/cli.h"
#include "aquaservo/plant_sim/pil_image.h"
#include "aquaservo/plant_sim/pil_run.h"
#include "report.h"
#include "target_census.h"

namespace aquaservo::aquabench {
namespace {

constexpr int kBatches = 5;

// build/<preset>/bin/x.elf -> build/<preset>
std::string preset_dir_of(const std::string& elf) {
  const std::filesystem::path dir = std::filesystem::absolute(elf).parent_path().parent_path();
  return dir.string();
}

struct Cost {
  double median, min, max;
};

std::string json_cost_spread(const Cost& c) {
  return "{\"median\": " + json_number(c.median) + ", \"min\": " + json_number(c.min) +
         ", \"max\": " + json_number(c.max) + "}";
}

std::string json_footprint(const plant_sim::ImageFootprint& f, const plant_sim::TickStack& s) {
  return "\"flash_bytes\": " + std::to_string(f.flash_bytes) +
         ", \"ram_bytes\": " + std::to_string(f.ram_static_bytes) +
         ", \"stack_reserved_bytes\": " + std::to_string(f.stack_reserved_bytes) +
         ", \"stack_bytes_tick\": " + (s.ok ? std::to_string(s.bytes) : std::string("null")) +
         ", \"stack_root\": " + json_string(s.root) +
         (s.ok ? std::string() : ", \"stack_problem\": " + json_string(s.error));
}

// "148 B from ADC_IRQHandler", or why the stack has no bound.
std::string stack_text(const plant_sim::TickStack& s) {
  return s.ok ? std::to_string(s.bytes) + " B from " + s.root : "not bounded (" + s.error + ")";
}

bool footprint_of(const std::string& elf, const std::string& build_dir,
                  plant_sim::ImageFootprint& f, plant_sim::TickStack& s) {
  f = plant_sim::read_footprint(elf);
  if (!f.ok) {
    std::fprintf(stderr, "aquabench target: %s\n", f.error.c_str());
    return false;
  }
  // An unbounded tick stack is reported with the other figures (and makes
  // the run exit 1 at the end), so the footprint and the instruction
  // counts are still measured.
  s = plant_sim::tick_stack(build_dir);
  return true;
}


const std::pair<const char*, core::Estimator> kEstimators[] = {
    {"observer", core::Estimator::kObserver},
    {"measured", core::Estimator::kMeasured},
    {"differentiator", core::Estimator::kDifferentiator}};

// One QEMU image's instruction counts: plain and profiled step per estimator.
struct ImageBench {
  std::vector<Cost> costs = std::vector<Cost>(3), profiled = std::vector<Cost>(3);
};

// Starts elf under -icount shift=0 (QEMU machine from the image), checks
// it is `board` (else the error `what`) and benches every estimator;
// false with the error printed.
bool bench_image(const std::string& elf, protocol::BoardId board, const char* what,
                 std::uint32_t iterations, ImageBench& out) {
  plant_sim::PilTarget target;
  std::string err;
  plant_sim::PilLink link{plant_sim::PilLink::Kind::kQemu, elf};
  link.reply_timeout_ms = 30000;
  if (!target.open(link, /*icount=*/true, err)) {
    std::fprintf(stderr, "aquabench target: %s\n", err.c_str());
    return false;
  }
  if (target.hello().board != board) {
    std::fprintf(stderr, "aquabench target: %s\n", what);
    return false;
  }
  // Median (min..max) instructions per step over kBatches batches; false
  // (error printed) when the link fails.
  const auto measure = [&](core::Estimator e, bool profiled, Cost& c) {
    std::vector<double> per_step;
    for (int b = 0; b < kBatches; ++b) {
      protocol::BenchReply r{};
      const bool ok = profiled ? target.session().bench_motion(e, iterations, r, 60000)
                               : target.session().bench(e, iterations, r, 60000);
      if (!ok) {
        std::fprintf(stderr, "aquabench target: %s\n", target.session().error().c_str());
        return false;
      }
      const double ns_per_count = 1e9 / static_cast<double>(r.timestamp_hz);
      per_step.push_back(static_cast<double>(r.elapsed - r.baseline) * ns_per_count /
                         static_cast<double>(r.iterations));
    }
    std::sort(per_step.begin(), per_step.end());
    c = {per_step[per_step.size() / 2], per_step.front(), per_step.back()};
    return true;
  };
  for (std::size_t i = 0; i < 3; ++i)
    if (!measure(kEstimators[i].second, false, out.costs[i]) ||
        !measure(kEstimators[i].second, true, out.profiled[i]))
      return false;
  return true;
}

void print_bench(const ImageBench& b) {
  for (std::size_t i = 0; i < b.costs.size(); ++i)
    std::printf("  %-15s %7.2f instructions/step (%.2f..%.2f); profiled move %7.2f (%.2f..%.2f), "
                "generator + feedforward add %.2f\n",
                kEstimators[i].first, b.costs[i].median, b.costs[i].min, b.costs[i].max,
                b.profiled[i].median, b.profiled[i].min, b.profiled[i].max,
                b.profiled[i].median - b.costs[i].median);
}

// The per-estimator members of one image's JSON.
std::string json_bench(const ImageBench& b) {
  const auto map = [&](const char* key, auto value) {
    std::string j = std::string("\"") + key + "\": {";
    for (std::size_t i = 0; i < b.costs.size(); ++i)
      j += std::string(i ? ", " : "") + "\"" + kEstimators[i].first + "\": " + value(i);
    return j + "}";
  };
  return map("instructions_per_step", [&](std::size_t i) { return json_number(b.costs[i].median); }) +
         ",\n  " +
         map("instructions_per_step_spread", [&](std::size_t i) { return json_cost_spread(b.costs[i]); }) +
         ",\n  " +
         map("instructions_per_profiled_step", [&](std::size_t i) { return json_number(b.profiled[i].median); }) +
         ",\n  " + map("motion_added_instructions", [&](std::size_t i) {
           return json_number(b.profiled[i].median - b.costs[i].median);
         });
}

// The largest addition of the generator and feedforward to a plain step,
// over the estimators (slowest profiled batch less fastest plain one).
double max_motion_added(const ImageBench& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < b.costs.size(); ++i) m = std::max(m, b.profiled[i].max - b.costs[i].min);
  return m;
}

// Runs and prints one image's census into its JSON member; false with the
// error printed.
bool census_of(const std::string& elf, plant_sim::Arithmetic arithmetic, const ImageBench& b, std::string& json) {
  const TickCensus c = tick_census(elf, arithmetic);
  if (!c.ok) {
    std::fprintf(stderr, "aquabench target: %s\n", c.error.c_str());
    return false;
  }
  const double bound = c.max_instructions + max_motion_added(b);
  std::printf("  supervised tick census: %lld ticks of %d PIL runs, median %.0f, worst <= %.0f instructions "
              "(%s, tick %lld; resolution %.1f)\n",
              static_cast<long long>(c.ticks), c.runs, c.median_instructions, c.max_instructions,
              c.worst_run.c_str(), static_cast<long long>(c.worst_tick), c.instructions_per_count);
  std::printf("  supervised profiled tick <= %.0f instructions (worst supervised tick + the largest "
              "generator + feedforward addition, %.0f)\n",
              bound, max_motion_added(b));
  json = ",\n  \"tick_census\": {\"ticks\": " + std::to_string(c.ticks) + ", \"runs\": " +
         std::to_string(c.runs) + ", \"median_instructions\": " + json_number(c.median_instructions) +
         ", \"max_instructions\": " + json_number(c.max_instructions) + ", \"resolution_instructions\": " +
         json_number(c.instructions_per_count) + ", \"worst_run\": " + json_string(c.worst_run) +
         ", \"worst_tick\": " + std::to_string(c.worst_tick) +
         ", \"supervised_profiled_bound_instructions\": " + json_number(bound) + "}";
  return true;
}

}  // namespace

cli::Command target_command(TargetOptions& o) {
  const auto elf_check = [](const char* expected) {
    return [expected](const cli::Flag& self, const std::string& v) {
      std::string why;
      if (!plant_sim::check_arm_elf(v, why))
        throw cli::UsageError(self.name + ": " + why + " (expected the " + expected + " image)");
    };
  };
  return {"aquabench target", "instructions per control step on the Cortex-M4F and Cortex-M0 (QEMU -icount), flash, RAM, stack", {
      cli::text("--elf", "IMAGE", o.elf, "the qemu-m4f ARM ELF image (build/qemu-m4f/bin/aquaservo_qemu_mps2.elf)",
                "image to measure", elf_check("qemu-m4f")).needed(),
      cli::output("--json", o.json_path, "results as JSON", cli::kStdoutAllowed),
      cli::integer("--iterations", "N", "steps", o.iterations, 100, protocol::kMaxBenchIterations,
                   "control steps per batch"),
      cli::text("--build-dir", "DIR", o.build_dir, "a readable directory",
                "IMAGE's build tree, for the tick stack (default: the one holding its bin/)",
                [](const cli::Flag& self, const std::string& v) {
                  std::error_code ec;
                  if (!std::filesystem::is_directory(v, ec) || ::access(v.c_str(), R_OK | X_OK) != 0)
                    throw cli::UsageError(self.name + ": '" + v +
                                          "' is not a readable directory (expected the image's preset build tree)");
                }),
      cli::text("--board-elf", "ELF", o.board_elf, "the cortex-m4f ARM ELF image",
                "also report the board image's flash, RAM and stack", elf_check("cortex-m4f")),
      cli::text("--m0-elf", "ELF", o.m0_elf, "the qemu-m0 ARM ELF image (build/qemu-m0/bin/aquaservo_qemu_microbit.elf)",
                "also measure the Cortex-M0 image (QEMU microbit) beside", elf_check("qemu-m0")),
      cli::option("--census", o.census,
                  "also count each QEMU image's whole supervised tick over 11 closed-loop supervised PIL runs "
                  "(steps, Kalman at 5 um, eight fault kinds)"),
  }, ""};
}

int cmd_target(int argc, char** argv) {
  TargetOptions o;
  if (!cli::parse(target_command(o), argc, argv)) return 0;
  plant_sim::ImageFootprint foot;
  plant_sim::TickStack stack;
  if (!footprint_of(o.elf, o.build_dir.empty() ? preset_dir_of(o.elf) : o.build_dir, foot, stack))
    return 1;
  ImageBench m4f;
  if (!bench_image(o.elf, protocol::BoardId::kQemuMps2An386, "--elf must be the mps2-an386 (qemu-m4f) image",
                   o.iterations, m4f))
    return 1;

  std::printf("target: QEMU mps2-an386 (Cortex-M4F), -icount shift=0: 1 instruction per virtual ns\n");
  std::printf("  %u steps per batch, median of %d batches (min..max); empty-call baseline subtracted\n",
              o.iterations, kBatches);
  print_bench(m4f);
  std::printf("  image %s: flash %ld B, static RAM %ld B (+%ld B stack reserved), tick stack %s\n",
              o.elf.c_str(), foot.flash_bytes, foot.ram_static_bytes, foot.stack_reserved_bytes,
              stack_text(stack).c_str());
  std::string stack_problem = stack.ok ? "" : o.elf + ": tick stack " + stack_text(stack);
  std::string census_json;
  if (o.census && !census_of(o.elf, plant_sim::Arithmetic::kFloat, m4f, census_json)) return 1;

  std::string board_json;
  if (!o.board_elf.empty()) {
    plant_sim::ImageFootprint bf;
    plant_sim::TickStack bs;
    if (!footprint_of(o.board_elf, preset_dir_of(o.board_elf), bf, bs)) return 1;
    std::printf("  board image %s: flash %ld B, static RAM %ld B (+%ld B stack reserved), tick stack %s\n",
                o.board_elf.c_str(), bf.flash_bytes, bf.ram_static_bytes, bf.stack_reserved_bytes,
                stack_text(bs).c_str());
    if (!bs.ok && stack_problem.empty()) stack_problem = o.board_elf + ": tick stack " + stack_text(bs);
    board_json = ",\n  \"board_image\": {" + json_footprint(bf, bs) + "}";
  }

  std::string m0_json;
  if (!o.m0_elf.empty()) {
    plant_sim::ImageFootprint mf;
    plant_sim::TickStack ms;
    ImageBench m0;
    if (!footprint_of(o.m0_elf, preset_dir_of(o.m0_elf), mf, ms) ||
        !bench_image(o.m0_elf, protocol::BoardId::kQemuMicrobit, "--m0-elf must be the microbit (qemu-m0) image",
                     o.iterations, m0))
      return 1;
    std::printf("target: QEMU microbit (nRF51822, Cortex-M0, no FPU), -icount shift=0, 16 MHz timer\n");
    print_bench(m0);
    std::printf("  image %s: flash %ld B, static RAM %ld B (+%ld B stack reserved), tick stack %s\n",
                o.m0_elf.c_str(), mf.flash_bytes, mf.ram_static_bytes, mf.stack_reserved_bytes,
                stack_text(ms).c_str());
    if (!ms.ok && stack_problem.empty()) stack_problem = o.m0_elf + ": tick stack " + stack_text(ms);
    std::string m0_census;
    if (o.census && !census_of(o.m0_elf, plant_sim::Arithmetic::kFixed, m0, m0_census)) return 1;
    m0_json = ",\n  \"m0_image\": {\"board\": \"qemu-microbit\",\n  " + json_bench(m0) + ",\n  " +
              json_footprint(mf, ms) + m0_census + "}";
  }

  if (!o.json_path.empty()) {
    const std::string json = "{\n  \"board\": \"qemu-mps2-an386\",\n  \"method\": \"qemu -icount shift=0, "
                             "(steps - empty calls) / N\",\n  \"iterations\": " +
                             std::to_string(o.iterations) + ",\n  \"batches\": " + std::to_string(kBatches) +
                             ",\n  " + json_bench(m4f) + ",\n  " + json_footprint(foot, stack) + census_json +
                             board_json + m0_json + "\n}\n";
    cli::write_output("--json", o.json_path, json);
  }
  if (!stack_problem.empty()) throw cli::RunError(stack_problem);
  return 0;
}

}  // namespace aquaservo::aquabench
