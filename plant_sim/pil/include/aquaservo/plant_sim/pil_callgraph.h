// Worst-case stack depth of a target image from GCC's -fcallgraph-info=su output (.ci files,
// VCG text: one node per function with "N bytes (static|dynamic...)", one
// edge per call). Used by the stack budget test and aquabench target.
#pragma once

#include <cstddef>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace aquaservo::plant_sim {

/// A function of the call graph.
struct CgNode {
  long bytes = -1;         ///< frame size; -1 when no .ci file defines it
  bool bounded = true;     ///< false for dynamic (alloca/VLA) frames
  std::string label;       ///< human-readable name
  std::set<std::string> callees;
};

/// Merged call graph of many translation units.
struct CallGraph {
  std::map<std::string, CgNode> nodes;

  /// Parses every *.ci file below dir (recursively); returns files read,
  /// 0 when dir is not a readable directory. Never throws.
  int load_dir(const std::string& dir);
  /// Parses one .ci text.
  void load_text(const std::string& text);
};

/// Result of a worst-case search.
struct StackDepth {
  long bytes = 0;                 ///< deepest path's total frame bytes
  std::vector<std::string> path;  ///< root first
  std::vector<std::string> problems;  ///< unknown frames, dynamic frames, recursion
};

/// Deepest path from root (by node title). Any problem means the bound is
/// not proven.
StackDepth worst_case(const CallGraph& g, const std::string& root);

}  // namespace aquaservo::plant_sim
