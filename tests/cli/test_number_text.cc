// Numbers as typed (issue 17): every decimal number the tools print in
// help (every command of both tools), `aquasim params` (the file and the
// reference table), run summaries and --json, identify, the fault
// campaign is the shortest text that round-trips its own type:
// - a value exactly representable as a float (double(float(v)) == v) has
//   no more significant digits than the float's shortest form: a float
//   range bound prints "0.01", not "0.009999999776482582";
// - no value has more significant digits than the shortest round-trip of
//   its double ("0.47800000000000004" is k x 1e-3, not the tick's time
//   0.478, and "%.17g" text of a double is longer than needed).
// Integers (no '.', no exponent) and numbers inside words (fig10, x1,
// hashes) are not checked. Usage: test_number_text AQUASIM AQUABENCH WORKDIR.
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "check.h"

namespace {

std::string run(const std::string& cmd) {
  std::string out;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  CHECK(p != nullptr);
  if (p == nullptr) return out;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  pclose(p);
  return out;
}

// Significant digits of a decimal mantissa: no sign, point, leading or trailing zeros.
std::string significant(const std::string& text) {
  std::string d;
  for (char c : text) {
    if (c == 'e' || c == 'E') break;
    if (c >= '0' && c <= '9') d += c;
  }
  const std::size_t a = d.find_first_not_of('0');
  if (a == std::string::npos) return "";
  d = d.substr(a);
  return d.substr(0, d.find_last_not_of('0') + 1);
}

template <typename T>
std::string shortest(T v) {
  char b[64];
  return std::string(b, std::to_chars(b, b + sizeof b, v).ptr);
}

bool word_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

int bad_total = 0;

// Checks every number token of text; reports each offender with where.
void scan(const std::string& where, const std::string& text) {
  CHECK(!text.empty());
  const std::size_t n = text.size();
  std::size_t i = 0;
  int bad = 0;
  while (i < n) {
    const char c = text[i];
    const bool starts = (c >= '0' && c <= '9') || (c == '.' && i + 1 < n && text[i + 1] >= '0' && text[i + 1] <= '9');
    if (!starts || (i > 0 && (word_char(text[i - 1]) || text[i - 1] == '.'))) {
      ++i;
      continue;
    }
    // The token: digits [. digits] [e [+-] digits].
    std::size_t j = i;
    bool real = false;
    while (j < n && text[j] >= '0' && text[j] <= '9') ++j;
    if (j < n && text[j] == '.') {
      real = true;
      ++j;
      while (j < n && text[j] >= '0' && text[j] <= '9') ++j;
    }
    if (j + 1 < n && (text[j] == 'e' || text[j] == 'E')) {
      std::size_t k = j + 1;
      if (text[k] == '+' || text[k] == '-') ++k;
      if (k < n && text[k] >= '0' && text[k] <= '9') {
        real = true;
        j = k;
        while (j < n && text[j] >= '0' && text[j] <= '9') ++j;
      }
    }
    if (j < n && (word_char(text[j]) || (text[j] == '.' && j + 1 < n && text[j + 1] >= '0' && text[j + 1] <= '9'))) {
      while (j < n && (word_char(text[j]) || text[j] == '.')) ++j;  // part of a word or a version
      i = j;
      continue;
    }
    const std::string tok = text.substr(i, j - i);
    i = j;
    if (!real) continue;
    const double v = std::strtod(tok.c_str(), nullptr);
    const std::size_t digits = significant(tok).size();
    const bool is_float = static_cast<double>(static_cast<float>(v)) == v;
    const char* why = nullptr;
    if (is_float && digits > significant(shortest(static_cast<float>(v))).size())
      why = "a float printed longer than its shortest form";
    else if (digits > significant(shortest(v)).size())
      why = "longer than the shortest round-trip of its double";
    if (why != nullptr) {
      if (bad++ < 5) std::fprintf(stderr, "%s: '%s' is %s\n", where.c_str(), tok.c_str(), why);
    }
  }
  if (bad > 5) std::fprintf(stderr, "%s: ... %d offending numbers in all\n", where.c_str(), bad);
  bad_total += bad;
}

// The commands a tool's overview lists under "commands:".
std::vector<std::string> commands(const std::string& help) {
  std::vector<std::string> out;
  const std::size_t from = help.find("commands:\n");
  if (from == std::string::npos) return out;
  std::size_t at = from + 10;
  while (at + 2 < help.size() && help.compare(at, 2, "  ") == 0 && help[at + 2] != ' ') {
    const std::size_t end = help.find(' ', at + 2);
    out.push_back(help.substr(at + 2, end - at - 2));
    at = help.find('\n', at) + 1;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: test_number_text AQUASIM AQUABENCH WORKDIR\n");
    return 2;
  }
  const std::string sim = argv[1], bench = argv[2], dir = argv[3];
  for (const std::string& tool : {sim, bench}) {
    const std::string help = run(tool + " help");
    scan(tool + " help", help);
    const std::vector<std::string> cmds = commands(help);
    CHECK(cmds.size() >= 6);
    for (const std::string& c : cmds) scan(tool + " help " + c, run(tool + " help " + c));
  }
  scan("params", run(sim + " params"));
  scan("params --reference", run(sim + " params --reference"));
  scan("params --kp 2000 --estimator differentiator", run(sim + " params --kp 2000 --estimator differentiator"));
  const std::string params = dir + "/number_text.params";
  run(sim + " params --out " + params);
  const char* runs[] = {
      "--scenario short --json -",
      "--scenario long --plant nonlinear --json -",
      "--start 0.25 --target 0.3 --then 0.4:0.27 --duration 1 --json -",
      "--start 0.25 --sine 0.01:1 --duration 2 --json -",
      "--scenario short --fault valve-stuck@0.02 --json -",
      "--scenario short --noise-std 5e-6 --observer kalman --json -",
      "--scenario short --sensor analog --oversampling 16 --json -",
      "--scenario short --sensor ssi --json -",
  };
  for (const char* r : runs) scan(std::string("run ") + r, run(sim + " run " + r));
  scan("run --params", run(sim + " run --scenario short --params " + params + " --json -"));
  const std::string ident = dir + "/number_text_ident.csv";
  scan("identify-run", run(sim + " identify-run --noise-std 5e-6 --duration 3 --csv " + ident));
  scan("identify", run(sim + " identify --csv " + ident));
  scan("design", run(sim + " design"));
  scan("design --json", run(sim + " design --json"));
  run(sim + " faults --out " + dir + "/number_text_faults");
  scan("faults", run("cat " + dir + "/number_text_faults/fault_campaign.md " + dir +
                     "/number_text_faults/fault_campaign.json"));
  CHECK(bad_total == 0);
  return aquaservo::test::finish("test_number_text");
}
