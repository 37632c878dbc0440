// aquasim: the host simulator front end. Runs the firmware control loop
// against the plant model in lockstep and reproduces the paper.
#include <cstdio>
#include <cstring>
#include <exception>

#include "aquaservo/cli/cli.h"
#include "commands.h"

namespace {

constexpr const char* kUsage =
    "usage: aquasim design [--params FILE] [--json] [--kp V_PER_M] [--pf RAD_S]\n"
    "                      [--design paper|discrete] [--estimator measured|observer|differentiator]\n"
    "                      [--wn-scale S] [--kqa-scale S] [--delta-scale S]\n"
    "       aquasim params [--params FILE] [--kp ..] [--pf ..] [--design ..] [--estimator ..]\n"
    "                      [--out FILE] [--reference]\n"
    "       aquasim run --scenario short|long [--params FILE] [--estimator measured|observer|differentiator]\n"
    "                   [--design paper|discrete] [--kp V_PER_M] [--pf RAD_S] [--wn-scale S]\n"
    "                   [--kqa-scale S] [--delta-scale S] [--observer-x0 M] [--duration S]\n"
    "                   [--noise-std M] [--seed N] [--adc-bits B] [--dac-bits B]\n"
    "                   [--csv FILE] [--svg FILE]\n"
    "                   [--pil QEMU_IMAGE.elf | --serial DEVICE]\n"
    "       aquasim paper --out DIR\n";

}  // namespace

int main(int argc, char** argv) {
  using namespace aquaservo::aquasim;
  using namespace aquaservo::cli;
  if (argc < 2) {
    std::fputs("aquasim: error: no command given (design|params|run|paper); aquasim --help lists the flags\n",
               stderr);
    return kUsageExit;
  }
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      std::fputs(kUsage, stdout);
      return 0;
    }
  try {
    if (std::strcmp(argv[1], "design") == 0) return cmd_design(argc, argv);
    if (std::strcmp(argv[1], "run") == 0) return cmd_run(argc, argv);
    if (std::strcmp(argv[1], "params") == 0) return cmd_params(argc, argv);
    if (std::strcmp(argv[1], "paper") == 0) return cmd_paper(argc, argv);
    throw UsageError(std::string("unknown command '") + argv[1] + "' (design|params|run|paper)");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "aquasim: error: %s\n", e.what());
    return kUsageExit;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aquasim: error: %s\n", e.what());
    return 1;
  }
}
