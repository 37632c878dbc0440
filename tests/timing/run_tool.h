// Runs a built program from a test and captures its exit code and output.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

namespace aquaservo::test {

/// Exit code and captured streams of one run.
struct ToolRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Contents of a file, or empty if it does not exist.
inline std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// True when path exists.
inline bool exists(const std::string& path) { return access(path.c_str(), F_OK) == 0; }

/// A fresh scratch directory for this test process.
inline std::string scratch_dir(const char* name) {
  std::string tmpl = std::string("/tmp/") + name + ".XXXXXX";
  const char* d = mkdtemp(tmpl.data());
  return d != nullptr ? std::string(d) : std::string("/tmp");
}

/// Runs `env_prefix exe args` through the shell, output to files in dir.
inline ToolRun run_tool(const std::string& dir, const std::string& exe, const std::string& args,
                        const std::string& env_prefix = "") {
  const std::string out = dir + "/stdout.txt", err = dir + "/stderr.txt";
  const std::string cmd = env_prefix + " '" + exe + "' " + args + " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  ToolRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  std::printf("$ %s -> %d\n", cmd.c_str(), r.exit_code);
  return r;
}

}  // namespace aquaservo::test
