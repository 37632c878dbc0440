#include "cyclictest.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

namespace aquaservo::aquabench {
namespace {

// Reads a command's stdout and stderr; false if it could not start.
bool capture(const std::string& command, std::string& output, int& status) {
  std::FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (p == nullptr) return false;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) output.append(buf, n);
  status = pclose(p);
  return true;
}

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

double field_after_colon(const std::string& line) {
  return std::strtod(line.c_str() + line.find(':') + 1, nullptr);
}

double value_at_rank(const CyclictestResult& r, double q) {
  std::uint64_t rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(r.count)));
  if (rank == 0) rank = 1;
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < r.bins.size(); ++i) {
    seen += r.bins[i];
    if (seen >= rank) return static_cast<double>(i);
  }
  return r.max_us;
}

}  // namespace

std::string find_cyclictest() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string exe = (dir.empty() ? "." : dir) + "/cyclictest";
    if (access(exe.c_str(), X_OK) == 0) return exe;
  }
  return {};
}

bool run_cyclictest(const std::string& exe, int priority, int cpu, int seconds,
                    CyclictestResult& out, std::string& why) {
  std::string help;
  int status = 0;
  capture(exe + " --help", help, status);
  const bool has_nanosleep_flag = help.find("--nanosleep") != std::string::npos;
  out.command = exe + " -m" + (has_nanosleep_flag ? " -n" : "") + " -i1000 -p " +
                std::to_string(priority) + (cpu >= 0 ? " -a " + std::to_string(cpu) : "") +
                " -D " + std::to_string(seconds) + " -q -h " + std::to_string(kCyclictestBinsUs);
  std::string text;
  if (!capture(out.command, text, status)) {
    why = "cannot start '" + out.command + "'";
    return false;
  }
  out.bins.assign(kCyclictestBinsUs, 0);
  bool saw_histogram = false;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty()) continue;
    if (line[0] >= '0' && line[0] <= '9') {
      unsigned long bin = 0;
      unsigned long long n = 0;
      if (std::sscanf(line.c_str(), "%lu %llu", &bin, &n) == 2 && bin < out.bins.size()) {
        out.bins[bin] = n;
        saw_histogram = true;
      }
    } else if (starts_with(line, "# Total:")) {
      out.count = static_cast<std::uint64_t>(field_after_colon(line));
    } else if (starts_with(line, "# Min Latencies:")) {
      out.min_us = field_after_colon(line);
    } else if (starts_with(line, "# Max Latencies:")) {
      out.max_us = field_after_colon(line);
    } else if (starts_with(line, "# Histogram Overflows:")) {
      out.overflow = static_cast<std::uint64_t>(field_after_colon(line));
    }
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !saw_histogram || out.count == 0) {
    const std::size_t nl = text.find('\n');
    why = "'" + out.command + "' failed (status " + std::to_string(status) + "): " +
          text.substr(0, nl == std::string::npos ? text.size() : nl);
    return false;
  }
  return true;
}

Percentiles percentiles(const CyclictestResult& r) {
  return {r.min_us, value_at_rank(r, 0.5), value_at_rank(r, 0.99), value_at_rank(r, 0.999),
          r.max_us};
}

}  // namespace aquaservo::aquabench
