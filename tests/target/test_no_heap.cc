// The target images use no heap: none of the allocator's entry points is
// linked in. Reads the symbol table with the cross nm.
//
// usage: test_no_heap NM IMAGE.elf...
#include <cstdio>
#include <set>
#include <string>

#include "check.h"

namespace {

// Symbols every allocator path in newlib(-nano) and libstdc++ goes through.
const std::set<std::string> kHeapSymbols = {
    "malloc", "_malloc_r", "free", "_free_r", "calloc", "_calloc_r", "realloc", "_realloc_r",
    "sbrk", "_sbrk", "_sbrk_r", "_Znwj", "_Znaj", "_ZdlPv", "_ZdaPv", "_ZdlPvj",
    "__cxa_allocate_exception"};

std::set<std::string> symbols(const std::string& nm, const std::string& elf) {
  std::set<std::string> out;
  const std::string cmd = nm + " --defined-only " + elf + " 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return out;
  char line[1024];
  while (std::fgets(line, sizeof line, p) != nullptr) {
    std::string s(line);
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    const std::size_t sp = s.rfind(' ');
    if (sp != std::string::npos) out.insert(s.substr(sp + 1));
  }
  pclose(p);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s NM IMAGE.elf...\n", argv[0]);
    return 2;
  }
  for (int i = 2; i < argc; ++i) {
    const std::set<std::string> syms = symbols(argv[1], argv[i]);
    // The table was really read: the image's own entry points are there.
    CHECK(syms.count("Reset_Handler") == 1);
    CHECK(syms.count("main") == 1);
    CHECK(syms.count("aquaservo_on_tick") == 1);
    int found = 0;
    for (const std::string& h : kHeapSymbols) {
      if (syms.count(h) != 0) {
        std::fprintf(stderr, "%s: heap symbol %s is linked in\n", argv[i], h.c_str());
        ++found;
      }
    }
    CHECK(found == 0);
    std::printf("%s: %zu symbols, no heap entry point\n", argv[i], syms.size());
  }
  return aquaservo::test::finish("test_no_heap");
}
