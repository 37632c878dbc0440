// The microbit image's two parameter-flash pages (param_flash.h): 1 KiB
// each and page-aligned, erased (all ones) in the image, so that QEMU's
// -kernel loads them erased and a fresh board boots from the defaults.
#include "aquaservo/hal/param_flash.h"

namespace {
constexpr aquaservo::hal::MicrobitParamPages erased_pages() {
  aquaservo::hal::MicrobitParamPages p{};
  for (auto& page : p.words)
    for (auto& word : page) word = 0xFFFFFFFFu;
  return p;
}
}  // namespace

// .rodata.*: placed in flash with the constants (toolchain/ld/sections.ld);
// used: nothing else names it, and --gc-sections must keep it.
extern "C" [[gnu::used, gnu::section(".rodata.aquaservo_param_pages"), gnu::aligned(1024)]] constinit const
    aquaservo::hal::MicrobitParamPages aquaservo_param_pages = erased_pages();
