// Worst-case stack of a target image's tick path, from the compiler's own
// per-function frame sizes (-fcallgraph-info=su), against a stated budget.
//
// usage: test_stack_budget CI_DIR ROOT ENTRY_BYTES BUDGET_BYTES
//   CI_DIR       build directory of the image (its .ci files)
//   ROOT         entry function of the tick path (Position_IRQHandler on the
//                STM32, aquaservo_on_tick on QEMU)
//   ENTRY_BYTES  what the hardware pushes before ROOT runs (the Cortex-M4F
//                extended exception frame, 26 words + alignment = 108)
//   BUDGET_BYTES the budget the sum must not exceed
#include <cstdio>
#include <cstdlib>
#include <string>

#include "aquaservo/plant_sim/pil_callgraph.h"
#include "check.h"

namespace {

using aquaservo::plant_sim::CallGraph;
using aquaservo::plant_sim::worst_case;

// The analyser itself, on a graph with known answers, so a broken parser
// cannot pass the budget check by finding nothing.
void check_analyser() {
  CallGraph g;
  g.load_text(
      "node: { title: \"a\" label: \"a\\nf.c:1:1\\n16 bytes (static)\" }\n"
      "node: { title: \"b\" label: \"b\\nf.c:2:1\\n32 bytes (static)\" }\n"
      "node: { title: \"c\" label: \"c\\nf.c:3:1\\n8 bytes (static)\" }\n"
      "node: { title: \"d\" label: \"d\\nf.c:4:1\\n100 bytes (static)\" }\n"
      "edge: { sourcename: \"a\" targetname: \"b\" }\n"
      "edge: { sourcename: \"b\" targetname: \"c\" }\n"
      "edge: { sourcename: \"a\" targetname: \"d\" }\n"
      "node: { title: \"r\" label: \"r\\nf.c:5:1\\n8 bytes (static)\" }\n"
      "edge: { sourcename: \"r\" targetname: \"r\" }\n"
      "node: { title: \"x\" label: \"x\\nf.c:6:1\\n8 bytes (dynamic)\" }\n"
      "edge: { sourcename: \"x\" targetname: \"ext\" }\n");
  const auto a = worst_case(g, "a");
  CHECK(a.bytes == 116);
  CHECK(a.problems.empty());
  CHECK(a.path.size() == 2 && a.path[1] == "d");
  CHECK(!worst_case(g, "r").problems.empty());  // recursion is not bounded
  CHECK(worst_case(g, "x").problems.size() == 2);  // dynamic frame + unknown callee
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s CI_DIR ROOT ENTRY_BYTES BUDGET_BYTES\n", argv[0]);
    return 2;
  }
  check_analyser();
  const std::string root = argv[2];
  const long entry = std::atol(argv[3]);
  const long budget = std::atol(argv[4]);

  CallGraph g;
  const int files = g.load_dir(argv[1]);
  CHECK(files >= 2);
  const auto d = worst_case(g, root);
  for (const std::string& p : d.problems) std::fprintf(stderr, "stack: %s\n", p.c_str());
  CHECK(d.problems.empty());
  CHECK(d.bytes > 0);
  const long total = d.bytes + entry;
  std::printf("tick path from %s: %ld bytes of frames + %ld entry = %ld bytes (budget %ld)\n",
              root.c_str(), d.bytes, entry, total, budget);
  for (const std::string& f : d.path) std::printf("  %s\n", f.c_str());
  CHECK(total <= budget);
  return aquaservo::test::finish("test_stack_budget");
}
