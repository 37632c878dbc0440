#include "aquaservo/plant_sim/pil_callgraph.h"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace aquaservo::plant_sim {

namespace {

// Value of key: "..." in a VCG line (no escaped quotes occur in titles).
std::string field(const std::string& line, const std::string& key) {
  const std::string k = key + ": \"";
  const std::size_t at = line.find(k);
  if (at == std::string::npos) return {};
  const std::size_t begin = at + k.size();
  const std::size_t end = line.find('"', begin);
  return end == std::string::npos ? std::string{} : line.substr(begin, end - begin);
}

}  // namespace

void CallGraph::load_text(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("node:", 0) == 0) {
      const std::string title = field(line, "title");
      const std::string label = field(line, "label");
      CgNode& n = nodes[title];
      const std::size_t b = label.rfind("\\n");
      const std::string tail = b == std::string::npos ? label : label.substr(b + 2);
      const std::size_t sp = tail.find(" bytes (");
      if (sp != std::string::npos) {
        n.bytes = std::stol(tail.substr(0, sp));
        n.bounded = tail.find("dynamic") == std::string::npos ||
                    tail.find("bounded") != std::string::npos;
        n.label = label.substr(0, label.find("\\n"));
      } else if (n.label.empty()) {
        n.label = label.substr(0, label.find("\\n"));
      }
    } else if (line.rfind("edge:", 0) == 0) {
      nodes[field(line, "sourcename")].callees.insert(field(line, "targetname"));
    }
  }
}

int CallGraph::load_dir(const std::string& dir) {
  int files = 0;
  // error_code forms: a file, a missing or an unreadable directory yields
  // no files (the callers' error) instead of an exception.
  std::error_code ec;
  namespace fs = std::filesystem;
  for (fs::recursive_directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec),
       end;
       !ec && it != end; it.increment(ec)) {
    const fs::directory_entry& e = *it;
    if (!e.is_regular_file(ec) || e.path().extension() != ".ci") continue;
    // CMake's compiler-identification objects are not part of any image.
    if (e.path().string().find("CompilerId") != std::string::npos) continue;
    std::ifstream f(e.path());
    std::stringstream ss;
    ss << f.rdbuf();
    load_text(ss.str());
    ++files;
  }
  return files;
}

namespace {

// Library routines the compiler calls, which have no .su entry; each
// frame read from its disassembly (arm-none-eabi 12.2). newlib's Thumb-2
// memset is a leaf that pushes {r4, r5, lr}, 12 bytes. The Cortex-M0
// image's integer helpers (ARMv6-M multilib, the fixed-point step's):
// memcpy pushes {r4-r7, lr} (20); __aeabi_lmul {r4-r7, lr} then {r7, lr}
// (28); __aeabi_uidiv (__udivsi3) {r0, lr} on its divide-by-zero path,
// whose __aeabi_idiv0 only returns (8); __clzdi2 {r4, lr} around its
// calls of __clzsi2 (8, their total); __clzsi2 and __ctzsi2 use no stack.
// The soft-float routines are deliberately absent: on the M0's tick path
// they are an error of their own (toolchain/check_tick_float.py).
long library_leaf_bytes(const std::string& name) {
  if (name == "memset") return 12;
  if (name == "memcpy") return 20;
  if (name == "__aeabi_lmul") return 28;
  if (name == "__aeabi_uidiv" || name == "__udivsi3") return 8;
  if (name == "__clzdi2") return 8;
  if (name == "__clzsi2" || name == "__ctzsi2") return 0;
  return -1;
}

StackDepth search(const CallGraph& g, const std::string& name, std::set<std::string>& on_path) {
  StackDepth d;
  const auto it = g.nodes.find(name);
  const long leaf = library_leaf_bytes(name);
  if (leaf >= 0 && (it == g.nodes.end() || it->second.bytes < 0) &&
      (it == g.nodes.end() || it->second.callees.empty())) {
    d.bytes = leaf;
    d.path = {name + " (library leaf)"};
    return d;
  }
  if (it == g.nodes.end() || it->second.bytes < 0) {
    d.problems.push_back("no stack size for " + name);
    d.path = {name};
    return d;
  }
  const CgNode& n = it->second;
  if (!n.bounded) d.problems.push_back("dynamic frame in " + n.label);
  on_path.insert(name);
  StackDepth deepest;
  for (const std::string& c : n.callees) {
    if (on_path.count(c) != 0) {
      d.problems.push_back("recursion through " + c);
      continue;
    }
    StackDepth sub = search(g, c, on_path);
    d.problems.insert(d.problems.end(), sub.problems.begin(), sub.problems.end());
    if (sub.bytes > deepest.bytes || deepest.path.empty()) deepest = sub;
  }
  on_path.erase(name);
  d.bytes = n.bytes + deepest.bytes;
  d.path = {n.label};
  d.path.insert(d.path.end(), deepest.path.begin(), deepest.path.end());
  return d;
}

}  // namespace

StackDepth worst_case(const CallGraph& g, const std::string& root) {
  std::set<std::string> on_path;
  return search(g, root, on_path);
}

}  // namespace aquaservo::plant_sim
