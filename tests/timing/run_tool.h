// Runs a built program from a test and captures its exit code and output.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <filesystem>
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

/// A fresh scratch directory for this test process, removed with
/// everything in it when the object goes out of scope. A test that cannot
/// get one stops at once rather than write into a shared directory.
class ScratchDir {
 public:
  explicit ScratchDir(const char* name) {
    std::string tmpl = std::string("/tmp/") + name + ".XXXXXX";
    if (mkdtemp(tmpl.data()) == nullptr) {
      std::perror("mkdtemp");
      std::exit(1);
    }
    path_ = tmpl;
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  ~ScratchDir() { std::filesystem::remove_all(path_); }
  /// The directory's path.
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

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
