#include "aquaservo/plant_sim/pil_image.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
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

// The whole file, or false.
bool read_all(const std::string& path, std::vector<unsigned char>& b) {
  // libstdc++ reports a failed read() inside the iterator as an exception
  // (e.g. a file replaced by a directory since the check).
  try {
    std::ifstream in(path, std::ios::binary);
    b.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    return !in.bad();
  } catch (const std::exception&) {
  }
  return false;
}

// ULEB128 at b[at], advancing at; false past end.
bool uleb(const std::vector<unsigned char>& b, std::size_t end, std::size_t& at, std::uint32_t& v) {
  v = 0;
  for (unsigned shift = 0; at < end && shift < 35; shift += 7) {
    const unsigned char c = b[at++];
    v |= static_cast<std::uint32_t>(c & 0x7F) << shift;
    if ((c & 0x80) == 0) return true;
  }
  return false;
}

// Tag_CPU_arch (6) of the "aeabi" file attributes in the section at
// [off, off + size) (ARM IHI 0045, "Build attributes"); -1 when absent.
long cpu_arch(const std::vector<unsigned char>& b, std::size_t off, std::size_t size) {
  const std::size_t end = off + size;
  if (size < 1 || end > b.size() || b[off] != 'A') return -1;
  std::size_t sub = off + 1;
  while (sub + 4 <= end) {
    const std::uint32_t len = le32(b, sub);
    if (len < 4 || sub + len > end) return -1;
    const std::size_t sub_end = sub + len;
    std::size_t at = sub + 4;
    const std::string vendor(reinterpret_cast<const char*>(&b[at]), strnlen(reinterpret_cast<const char*>(&b[at]), sub_end - at));
    at += vendor.size() + 1;
    while (vendor == "aeabi" && at + 5 <= sub_end) {
      const unsigned char kind = b[at];  // 1: file attributes
      const std::uint32_t sz = le32(b, at + 1);
      if (sz < 5 || at + sz > sub_end) return -1;
      std::size_t t = at + 5;
      const std::size_t t_end = at + sz;
      while (kind == 1 && t < t_end) {
        std::uint32_t tag = 0, v = 0;
        if (!uleb(b, t_end, t, tag)) return -1;
        // NTBS-valued tags: 4, 5, 67, and 32 (a ULEB then a string); odd
        // tags above 32 are strings too. Everything else is a ULEB.
        const bool string = tag == 4 || tag == 5 || tag == 67 || (tag > 32 && (tag & 1) != 0);
        if (tag == 32 && !uleb(b, t_end, t, v)) return -1;
        if (string || tag == 32) {
          while (t < t_end && b[t] != 0) ++t;
          ++t;
          continue;
        }
        if (!uleb(b, t_end, t, v)) return -1;
        if (tag == 6) return v;
      }
      at = t_end;
    }
    sub = sub_end;
  }
  return -1;
}

}  // namespace

bool qemu_machine_of(const std::string& elf_path, std::string& machine, std::string& why) {
  if (!check_arm_elf(elf_path, why)) return false;
  std::vector<unsigned char> b;
  if (!read_all(elf_path, b) || b.size() < 52) {
    why = "cannot read '" + elf_path + "'";
    return false;
  }
  const std::uint32_t shoff = le32(b, 32);
  const std::uint16_t shentsize = le16(b, 46), shnum = le16(b, 48);
  if (shentsize < 40 || shoff + static_cast<std::uint64_t>(shnum) * shentsize > b.size()) {
    why = elf_path + ": section table out of bounds";
    return false;
  }
  constexpr std::uint32_t kShtArmAttributes = 0x70000003;
  long arch = -1;
  for (std::uint16_t i = 0; i < shnum && arch < 0; ++i) {
    const std::size_t h = shoff + static_cast<std::size_t>(i) * shentsize;
    if (le32(b, h + 4) == kShtArmAttributes) arch = cpu_arch(b, le32(b, h + 16), le32(b, h + 20));
  }
  // Tag_CPU_arch values: 11 ARMv6-M, 12 ARMv6S-M, 13 ARMv7E-M.
  if (arch == 11 || arch == 12) machine = "microbit";
  else if (arch == 13) machine = "mps2-an386";
  else {
    why = "'" + elf_path + "' is built for " +
          (arch < 0 ? std::string("no stated architecture") : "ARM architecture tag " + std::to_string(arch)) +
          ", not ARMv6-M (QEMU microbit) or ARMv7E-M (QEMU mps2-an386)";
    return false;
  }
  return true;
}

bool check_arm_elf(const std::string& path, std::string& why) {
  // stat first: a directory opens and then fails every read (EISDIR).
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    why = "cannot read '" + path + "': " + std::strerror(errno);
    return false;
  }
  if (!S_ISREG(st.st_mode)) {
    why = "'" + path + "' is " + (S_ISDIR(st.st_mode) ? "a directory" : "not a regular file") +
          ", not an image";
    return false;
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    why = "cannot read '" + path + "': " + std::strerror(errno);
    return false;
  }
  // e_ident[16], e_type (16 bit), e_machine (16 bit), little-endian.
  unsigned char h[20] = {};
  const ssize_t n = ::read(fd, h, sizeof h);
  ::close(fd);
  constexpr unsigned kElfClass32 = 1, kElfData2Lsb = 1, kEtExec = 2, kEmArm = 40;
  if (n != static_cast<ssize_t>(sizeof h) || std::memcmp(h, "\x7f" "ELF", 4) != 0) {
    why = "'" + path + "' is not an ELF file";
    return false;
  }
  const unsigned type = h[16] | h[17] << 8, machine = h[18] | h[19] << 8;
  if (h[4] != kElfClass32 || h[5] != kElfData2Lsb || machine != kEmArm || type != kEtExec) {
    why = "'" + path + "' is not an ELF32 little-endian ARM executable (class " +
          std::to_string(h[4]) + ", machine " + std::to_string(machine) + ", type " +
          std::to_string(type) + ", not 1, 40, 2)";
    return false;
  }
  return true;
}

ImageFootprint read_footprint(const std::string& elf_path) {
  ImageFootprint f;
  if (!check_arm_elf(elf_path, f.error)) return f;
  std::vector<unsigned char> b;
  if (!read_all(elf_path, b)) {
    f.error = "cannot read '" + elf_path + "'";
    return f;
  }
  if (b.size() < 52) {  // the ELF32 header
    f.error = elf_path + ": truncated ELF header";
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
    const std::size_t at = strtab + name;
    const std::string sname =
        at < b.size() ? std::string(reinterpret_cast<const char*>(&b[at]),
                                    strnlen(reinterpret_cast<const char*>(&b[at]), b.size() - at))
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
  const auto irq = g.nodes.find("Position_IRQHandler");
  const bool interrupt = irq != g.nodes.end() && irq->second.bytes >= 0;
  t.root = interrupt ? "Position_IRQHandler" : "aquaservo_on_tick";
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
