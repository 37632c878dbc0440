// Input files read whole, but only what a text input can be: a regular
// file or a pipe (a shell's <(...)), never a directory or a device such as
// /dev/zero (which would read as empty or never end); of bounded size;
// without NUL bytes (a NUL would cut the error line that quotes the
// file). Host-only.
#pragma once

#include <cstddef>
#include <string>

namespace aquaservo::plant_sim {

/// Largest text input any tool reads: 64 MiB, over ten times the largest
/// trace a 60 s run writes (60 001 rows of at most ~250 bytes, ~15 MB).
inline constexpr std::size_t kMaxInputBytes = std::size_t{64} << 20;

/// Reads the regular file or pipe at path into text. False with a one-line reason
/// in why ("PATH: is a directory, not a file", "PATH: larger than N
/// bytes", "PATH:2: a NUL byte", ...) and text untouched otherwise.
/// Reading stops as soon as more than max_bytes arrived, so a file that
/// grows while it is read is refused too.
bool read_text_file(const std::string& path, std::string& text, std::string& why,
                    std::size_t max_bytes = kMaxInputBytes);

}  // namespace aquaservo::plant_sim
