// Footprint of a linked target image: flash and static RAM from the ELF
// section table, and the tick path's worst-case stack from the compiler's
// call-graph files in the image's build tree. Host-only.
#pragma once

#include <string>
#include <vector>

namespace aquaservo::plant_sim {

/// Bytes the Cortex-M4F pushes on interrupt entry with an active FP
/// context: the 26-word extended frame plus a possible 4-byte alignment pad.
inline constexpr long kExceptionFrameBytes = 108;

/// Section sums of an ELF image.
struct ImageFootprint {
  bool ok = false;
  std::string error;
  long flash_bytes = 0;           ///< loaded sections: vectors, code, constants, .data image
  long ram_static_bytes = 0;      ///< .data + .bss (the reserved stack excluded)
  long stack_reserved_bytes = 0;  ///< the .stack reservation of the linker script
};

/// True when path is a regular file starting with an ELF32 header for an
/// ARM (e_machine 40) executable (e_type 2), the form of both target
/// images. Otherwise false with a one-line reason in why that names path,
/// for a usage error. Reads 20 bytes; never throws.
bool check_arm_elf(const std::string& path, std::string& why);

/// The QEMU machine an image was built for, from its Tag_CPU_arch build
/// attribute (.ARM.attributes, "aeabi" subsection): ARMv6-M (v6-M, v6S-M)
/// is the Cortex-M0 microbit image ("microbit"), ARMv7E-M the Cortex-M4F
/// mps2-an386 image ("mps2-an386"). False with a one-line reason in why
/// for any other architecture or an image without the attribute
/// (check_arm_elf first). Never throws.
bool qemu_machine_of(const std::string& elf_path, std::string& machine, std::string& why);

/// Reads the section headers of a 32-bit little-endian ARM ELF image
/// (check_arm_elf first). Never throws: an unreadable or malformed file is
/// ok = false with the reason in error.
ImageFootprint read_footprint(const std::string& elf_path);

/// Worst-case stack of the tick path.
struct TickStack {
  bool ok = false;
  std::string error;
  std::string root;   ///< Position_IRQHandler (a board's tick interrupt) or aquaservo_on_tick
  long bytes = 0;     ///< frames + kExceptionFrameBytes when entered by interrupt
  std::vector<std::string> path;
};

/// Analyses the -fcallgraph-info files under build_dir (the image's
/// preset build directory).
TickStack tick_stack(const std::string& build_dir);

}  // namespace aquaservo::plant_sim
