// aquabench target end to end: JSON keys and figures against the bounds
// the hardware states (STM32F407: 1 MiB flash, 128 KiB SRAM, 16000 core
// cycles per 1 ms tick at 16 MHz), and bad input refused with exit 2.
//
// The footprint and instruction-count tables of docs/target.md are checked
// against this run: flash and static RAM within 3 %, tick-path stack within
// 8 B, instructions per step within 2 % (the tolerances docs/target.md
// states). A drifted figure fails here until the doc is updated.
//
// usage: test_aquabench_target AQUABENCH QEMU_IMAGE.elf BOARD_IMAGE.elf TMPDIR TARGET_MD
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "check.h"

namespace {

int run(const std::string& cmd, std::string& out) {
  out.clear();
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (p == nullptr) return -1;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
  const int status = pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The number after "key": at or after position from; NAN when absent.
double number_after(const std::string& json, const std::string& key, std::size_t from = 0) {
  const std::size_t at = json.find("\"" + key + "\": ", from);
  if (at == std::string::npos) return std::strtod("nan", nullptr);
  return std::strtod(json.c_str() + at + key.size() + 4, nullptr);
}

// The first number of a table cell, thousands separated by spaces
// ("14 348 B of 1 MiB" -> 14348, "66.02 (66.02 ...)" -> 66.02); NAN if none.
double cell_number(const std::string& cell) {
  std::string digits;
  std::size_t i = cell.find_first_of("0123456789");
  if (i == std::string::npos) return std::strtod("nan", nullptr);
  for (; i < cell.size(); ++i) {
    const char c = cell[i];
    if ((c >= '0' && c <= '9') || c == '.') digits += c;
    else if (!(c == ' ' && i + 1 < cell.size() && cell[i + 1] >= '0' && cell[i + 1] <= '9')) break;
  }
  return std::strtod(digits.c_str(), nullptr);
}

// Cell `column` (1 = first after the row label) of the Markdown table row
// of text starting with "| label"; NAN when absent.
double doc_figure(const std::string& text, const std::string& label, int column) {
  const std::size_t at = text.find("\n| " + label);
  if (at == std::string::npos) return std::strtod("nan", nullptr);
  const std::string row = text.substr(at + 1, text.find('\n', at + 1) - at - 1);
  std::size_t from = 0;
  for (int c = 0; c <= column; ++c) from = row.find('|', from) + 1;
  return cell_number(row.substr(from, row.find('|', from) - from));
}

void within(const char* what, double doc, double measured, double tol) {
  const bool ok = std::fabs(doc - measured) <= tol;
  std::printf("docs/target.md %s: %.2f, measured %.2f (tolerance %.2f)%s\n", what, doc, measured, tol,
              ok ? "" : "  <-- update docs/target.md");
  CHECK(ok);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: %s AQUABENCH QEMU_IMAGE BOARD_IMAGE TMPDIR TARGET_MD\n", argv[0]);
    return 2;
  }
  const std::string tool = argv[1], elf = argv[2], board = argv[3], tmp = argv[4];
  const std::string json_path = tmp + "/aquabench_target.json";
  std::remove(json_path.c_str());

  std::string out;
  const int rc = run(tool + " target --elf " + elf + " --board-elf " + board + " --iterations 5000 --json " +
                         json_path, out);
  std::fputs(out.c_str(), stdout);
  CHECK(rc == 0);
  std::ifstream f(json_path);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string json = ss.str();
  const std::size_t ips = json.find("\"instructions_per_step\": {");
  CHECK(ips != std::string::npos);
  const double observer = number_after(json, "observer", ips);
  const double measured = number_after(json, "measured", ips);
  const double differentiator = number_after(json, "differentiator", ips);
  std::printf("instructions per step: observer %.2f, measured %.2f, differentiator %.2f\n", observer,
              measured, differentiator);
  // The observer does a 3x3 prediction on top of the differentiator's
  // work; the measured estimator copies sensor values only.
  CHECK(measured > 10.0);
  CHECK(differentiator > measured);
  CHECK(observer > differentiator);
  CHECK(observer < 1600.0);  // 10 % of a 1 ms tick at 16 MHz, one instruction per cycle
  const double flash = number_after(json, "flash_bytes"), ram = number_after(json, "ram_bytes");
  const double stack = number_after(json, "stack_bytes_tick");
  CHECK(flash > 1000.0 && flash < 1024.0 * 1024.0);
  CHECK(ram > 0.0 && stack > 0.0);
  const std::size_t b = json.find("\"board_image\"");
  CHECK(b != std::string::npos);
  const double board_flash = number_after(json, "flash_bytes", b);
  const double board_ram = number_after(json, "ram_bytes", b);
  const double board_stack = number_after(json, "stack_reserved_bytes", b);
  CHECK(board_flash > 1000.0 && board_flash < 1024.0 * 1024.0);
  CHECK(board_ram + board_stack <= 128.0 * 1024.0);
  const double board_tick_stack = number_after(json, "stack_bytes_tick", b);

  // The documented figures (docs/target.md) against this measurement.
  std::ifstream md_file(argv[5]);
  std::stringstream md_text;
  md_text << md_file.rdbuf();
  const std::string md = md_text.str();
  CHECK(!md.empty());
  within("board flash", doc_figure(md, "flash (vectors", 1), board_flash, 0.03 * board_flash);
  within("QEMU flash", doc_figure(md, "flash (vectors", 2), flash, 0.03 * flash);
  within("board static RAM", doc_figure(md, "static RAM", 1), board_ram, 0.03 * board_ram);
  within("QEMU static RAM", doc_figure(md, "static RAM", 2), ram, 0.03 * ram);
  within("board tick stack", doc_figure(md, "tick path worst-case stack", 1), board_tick_stack, 8.0);
  within("QEMU tick stack", doc_figure(md, "tick path worst-case stack", 2), stack, 8.0);
  within("observer instructions/step", doc_figure(md, "observer (default)", 1), observer, 0.02 * observer);
  within("measured instructions/step", doc_figure(md, "measured |", 1) , measured, 0.02 * measured);
  within("differentiator instructions/step", doc_figure(md, "differentiator |", 1), differentiator,
         0.02 * differentiator);

  // Bad input: one line naming the flag, exit 2, no output file.
  const std::string bad_json = tmp + "/aquabench_target_bad.json";
  std::remove(bad_json.c_str());
  CHECK(run(tool + " target --elf /nonexistent.elf --json " + bad_json, out) == 2);
  CHECK(out.find("--elf") != std::string::npos);
  CHECK(out.find('\n') == out.size() - 1);
  CHECK(access(bad_json.c_str(), F_OK) != 0);
  CHECK(run(tool + " target --elf " + elf + " --iterations 0", out) == 2);
  CHECK(out.find("--iterations") != std::string::npos);
  CHECK(run(tool + " target", out) == 2);
  // Images that are not ELF32 ARM executables (a directory used to escape
  // as an uncaught std::ios_failure, exit 134): refused while parsing.
  const std::string text = tmp + "/aquabench_not_an_image.elf";
  std::ofstream(text) << "not an image\n";
  const struct {
    const char* flag;
    std::string args;
  } bad[] = {
      {"--elf", " --elf " + tmp},
      {"--elf", " --elf " + text},
      {"--elf", " --elf " + tool},  // a host executable: ELF64, x86-64
      {"--board-elf", " --elf " + elf + " --board-elf " + tmp},
      {"--board-elf", " --elf " + elf + " --board-elf " + text},
      {"--build-dir", " --elf " + elf + " --build-dir " + text},
  };
  for (const auto& b : bad) {
    const int code = run(tool + " target" + b.args + " --json " + bad_json, out);
    std::printf("%s: exit %d: %s", b.args.c_str(), code, out.c_str());
    CHECK(code == 2);
    CHECK(out.find(b.flag) != std::string::npos);
    CHECK(!out.empty() && out.find('\n') == out.size() - 1);
    CHECK(access(bad_json.c_str(), F_OK) != 0);
  }
  std::remove(text.c_str());
  // target's help lists every flag cmd_target accepts.
  CHECK(run(tool + " target --help", out) == 0);
  for (const char* flag : {"--elf", "--json", "--iterations", "--build-dir", "--board-elf"})
    CHECK(out.find("\n  " + std::string(flag) + " ") != std::string::npos);
  return aquaservo::test::finish("test_aquabench_target");
}
