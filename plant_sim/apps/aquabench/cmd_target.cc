// aquabench target. Method: the image's kBench request runs N control
// steps through an out-of-line call and N empty calls of the same shape,
// timed with the board's 25 MHz timer; under -icount shift=0 QEMU advances
// virtual time by exactly 1 ns per instruction, so (steps - empty) in ns
// divided by N is instructions per step, call overhead cancelled.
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

}  // namespace

cli::Command target_command(TargetOptions& o) {
  const auto elf_check = [](const char* expected) {
    return [expected](const cli::Flag& self, const std::string& v) {
      std::string why;
      if (!plant_sim::check_arm_elf(v, why))
        throw cli::UsageError(self.name + ": " + why + " (expected the " + expected + " image)");
    };
  };
  return {"aquabench target", "instructions per control step on the Cortex-M4F (QEMU -icount), flash, RAM, stack", {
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
  }, ""};
}

int cmd_target(int argc, char** argv) {
  TargetOptions o;
  if (!cli::parse(target_command(o), argc, argv)) return 0;
  plant_sim::ImageFootprint foot;
  plant_sim::TickStack stack;
  if (!footprint_of(o.elf, o.build_dir.empty() ? preset_dir_of(o.elf) : o.build_dir, foot, stack))
    return 1;

  plant_sim::PilTarget target;
  std::string err;
  plant_sim::PilLink link{plant_sim::PilLink::Kind::kQemu, o.elf};
  link.reply_timeout_ms = 30000;
  if (!target.open(link, /*icount=*/true, err)) {
    std::fprintf(stderr, "aquabench target: %s\n", err.c_str());
    return 1;
  }
  if (target.hello().board != protocol::BoardId::kQemuMps2An386) {
    std::fprintf(stderr, "aquabench target: --elf must be the mps2-an386 (qemu-m4f) image\n");
    return 1;
  }

  const std::pair<const char*, core::Estimator> estimators[] = {
      {"observer", core::Estimator::kObserver},
      {"measured", core::Estimator::kMeasured},
      {"differentiator", core::Estimator::kDifferentiator}};
  std::vector<Cost> costs;
  for (const auto& [name, e] : estimators) {
    std::vector<double> per_step;
    for (int b = 0; b < kBatches; ++b) {
      protocol::BenchReply r{};
      if (!target.session().bench(e, o.iterations, r, 60000)) {
        std::fprintf(stderr, "aquabench target: %s\n", target.session().error().c_str());
        return 1;
      }
      const double ns_per_count = 1e9 / static_cast<double>(r.timestamp_hz);
      per_step.push_back(static_cast<double>(r.elapsed - r.baseline) * ns_per_count /
                         static_cast<double>(r.iterations));
    }
    std::sort(per_step.begin(), per_step.end());
    costs.push_back({per_step[per_step.size() / 2], per_step.front(), per_step.back()});
  }

  std::printf("target: QEMU mps2-an386 (Cortex-M4F), -icount shift=0: 1 instruction per virtual ns\n");
  std::printf("  %u steps per batch, median of %d batches (min..max); empty-call baseline subtracted\n",
              o.iterations, kBatches);
  for (std::size_t i = 0; i < costs.size(); ++i)
    std::printf("  %-15s %7.2f instructions/step (%.2f..%.2f)\n", estimators[i].first,
                costs[i].median, costs[i].min, costs[i].max);
  std::printf("  image %s: flash %ld B, static RAM %ld B (+%ld B stack reserved), tick stack %s\n",
              o.elf.c_str(), foot.flash_bytes, foot.ram_static_bytes, foot.stack_reserved_bytes,
              stack_text(stack).c_str());
  std::string stack_problem = stack.ok ? "" : o.elf + ": tick stack " + stack_text(stack);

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

  if (!o.json_path.empty()) {
    std::string json = "{\n  \"board\": \"qemu-mps2-an386\",\n  \"method\": \"qemu -icount shift=0, "
                       "(steps - empty calls) / N\",\n  \"iterations\": " +
                       std::to_string(o.iterations) + ",\n  \"batches\": " + std::to_string(kBatches) +
                       ",\n  \"instructions_per_step\": {";
    for (std::size_t i = 0; i < costs.size(); ++i)
      json += std::string(i ? ", " : "") + "\"" + estimators[i].first + "\": " + json_number(costs[i].median);
    json += "},\n  \"instructions_per_step_spread\": {";
    for (std::size_t i = 0; i < costs.size(); ++i)
      json += std::string(i ? ", " : "") + "\"" + estimators[i].first + "\": " + json_cost_spread(costs[i]);
    json += "},\n  " + json_footprint(foot, stack) + board_json + "\n}\n";
    cli::write_output("--json", o.json_path, json);
  }
  if (!stack_problem.empty()) throw cli::RunError(stack_problem);
  return 0;
}

}  // namespace aquaservo::aquabench
