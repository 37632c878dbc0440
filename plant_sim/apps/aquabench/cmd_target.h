// aquabench target: the control step's cost on the Cortex-M4F instruction
// set (QEMU mps2-an386 under -icount shift=0) and the image's flash, RAM
// and tick-path stack.
#pragma once

namespace aquaservo::aquabench {

/// `aquabench target --elf IMAGE [--json FILE] [--iterations N]
/// [--build-dir DIR] [--board-elf ELF]`; returns the exit code.
int cmd_target(int argc, char** argv);

}  // namespace aquaservo::aquabench
