#include "aquaservo/plant_sim/pil_image.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>

#include "aquaservo/plant_sim/pil_callgraph.h"

namespace aquaservo::plant_sim {

namespace {

std::uint32_t le32(const std::vector<unsigned char>& b, std::size_t at) {
  return static_cast<std::uint32_t>(b[at]) | static_cast<std::uint32_t>(b[at + 1]) << 8 |
         static_cast<std::uint32_t>(b[at + 2]) << 16 | static_cast<std::uint32_t>(b[at + 3]) << 24;
}

std::uint16_t le16(const std::vector<unsigned char>& b, std::size_t at) {
  return static_cast<std::uint16_t>(b[at] | b[at + 1] << 8);
}

}  // namespace

ImageFootprint read_footprint(const std::string& elf_path) {
  ImageFootprint f;
  std::ifstream in(elf_path, std::ios::binary);
  if (!in) {
    f.error = "cannot read " + elf_path;
    return f;
  }
  const std::vector<unsigned char> b((std::istreambuf_iterator<char>(in)),
                                     std::istreambuf_iterator<char>());
  // ELF32 header (System V ABI): class 1 = 32-bit, data 1 = little-endian.
  if (b.size() < 52 || std::memcmp(b.data(), "\x7f" "ELF", 4) != 0 || b[4] != 1 || b[5] != 1) {
    f.error = elf_path + " is not a 32-bit little-endian ELF image";
    return f;
  }
  const std::uint32_t shoff = le32(b, 32);
  const std::uint16_t shentsize = le16(b, 46), shnum = le16(b, 48), shstrndx = le16(b, 50);
  if (shentsize < 40 || shoff + static_cast<std::uint64_t>(shnum) * shentsize > b.size() ||
      shstrndx >= shnum) {
    f.error = elf_path + ": section table out of bounds";
    return f;
  }
  const std::size_t strtab = le32(b, shoff + shstrndx * shentsize + 16);
  constexpr std::uint32_t kAlloc = 0x2, kWrite = 0x1, kNoBits = 8;
  for (std::uint16_t i = 0; i < shnum; ++i) {
    const std::size_t h = shoff + static_cast<std::size_t>(i) * shentsize;
    const std::uint32_t name = le32(b, h), type = le32(b, h + 4), flags = le32(b, h + 8),
                        size = le32(b, h + 20);
    if ((flags & kAlloc) == 0) continue;
    const std::string sname =
        strtab + name < b.size() ? std::string(reinterpret_cast<const char*>(&b[strtab + name]))
                                 : std::string();
    if (sname == ".stack") {
      f.stack_reserved_bytes += size;
      continue;
    }
    if (type != kNoBits) f.flash_bytes += size;
    if ((flags & kWrite) != 0) f.ram_static_bytes += size;
  }
  f.ok = true;
  return f;
}

TickStack tick_stack(const std::string& build_dir) {
  TickStack t;
  CallGraph g;
  if (g.load_dir(build_dir) == 0) {
    t.error = "no -fcallgraph-info (.ci) files under " + build_dir;
    return t;
  }
  const auto irq = g.nodes.find("ADC_IRQHandler");
  const bool interrupt = irq != g.nodes.end() && irq->second.bytes >= 0;
  t.root = interrupt ? "ADC_IRQHandler" : "aquaservo_on_tick";
  const StackDepth d = worst_case(g, t.root);
  if (!d.problems.empty()) {
    t.error = "stack of " + t.root + " not bounded: " + d.problems.front();
    return t;
  }
  t.bytes = d.bytes + (interrupt ? kExceptionFrameBytes : 0);
  t.path = d.path;
  t.ok = true;
  return t;
}

}  // namespace aquaservo::plant_sim
