// `aquasim paper --out DIR`: regenerates every figure of the paper that a
// simulation can make (Figs. 1-23), two beyond it (24: position noise, 25:
// profiled moves) and a Markdown table of the computed
// numbers beside the paper's.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "aquaservo/plant_sim/figures.h"
#include "aquaservo/plant_sim/sil_run.h"
#include "aquaservo/cli/cli.h"
#include "commands.h"
#include "paper_motion.h"
#include "noise_study.h"
#include "paper_figures.h"
#include "paper_table.h"

namespace aquaservo::aquasim {

using namespace cli;
Command paper_command(PaperOptions& o) {
  return {"aquasim paper", "regenerates every simulated figure of the paper (Figs. 1-23), Fig. 24 (position noise), Fig. 25 (profiled moves) and results.md", {
      text("--out", "DIR", o.out_dir, "a directory (created with its parents if missing)",
           "where the SVG figures and results.md are written").needed(),
  }, ""};
}

int cmd_paper(int argc, char** argv) {
  PaperOptions o;
  if (!parse(paper_command(o), argc, argv)) return 0;
  const std::string& dir = o.out_dir;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);  // like mkdir -p: out/paper on a fresh clone
  if (ec || !std::filesystem::is_directory(dir))
    throw UsageError("--out: cannot create directory '" + dir + "': " +
                     (ec ? ec.message() : std::string("a file of that name exists")));
  // Every file the run will replace is checked now, not at the end.
  require_creatable("--out", dir + "/results.md");
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("fig", 0) == 0 && entry.path().extension() == ".svg")
      require_creatable("--out", entry.path().string());
  }

  const PaperRuns runs = run_paper_cases();
  const NoiseStudy noise = run_noise_study();
  const MotionRuns moves = run_motion_cases();
  std::vector<std::pair<std::string, std::string>> files;  // name, content
  for (const Figure& f : paper_figures(runs, noise, moves)) files.emplace_back(f.name, plant_sim::render_svg(f));
  files.emplace_back("results.md", results_markdown(runs) + "\n" + noise_markdown(noise) + motion_markdown(moves));

  for (const auto& [name, content] : files) write_output("--out", dir + "/" + name, content);
  std::printf("wrote %zu files to %s\n", files.size(), dir.c_str());
  return 0;
}

}  // namespace aquaservo::aquasim
