// The virtual axis's parameter flash in a file (hal/virtual_axis,
// FileParamFlash) under the storage of params/storage.h, killed after
// every possible number of operations: the process dies (kill -9) after
// the n-th erase or word it wrote through to the file, the file is opened
// again as at the next start, and boot must yield exactly the old set or
// exactly the new one, never the defaults while a valid copy existed.
// Writes through a process death are whole (one pwrite per erase or word,
// page cache kept), so the cut is at operation boundaries; torn words are
// the NOR model's concern (test_param_storage). Also: a file of another
// size is refused, a new file starts erased, the file is the memory image.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "aquaservo/hal/file_param_flash.h"
#include "aquaservo/params/storage.h"
#include "check.h"

using aquaservo::hal::FileParamFlash;
namespace params = aquaservo::params;

namespace {

// FileParamFlash until `budget` operations were done; then every
// operation fails without touching the file, as after the process died.
struct DyingFlash {
  FileParamFlash flash;
  long budget = -1;  // -1: never dies
  long ops = 0;
  bool spend() {
    if (budget >= 0 && ops >= budget) return false;
    ++ops;
    return true;
  }
  bool erase_slot(std::uint32_t s) { return spend() && flash.erase_slot(s); }
  bool program_word(std::uint32_t s, std::uint32_t i, std::uint32_t w) { return spend() && flash.program_word(s, i, w); }
  std::uint32_t read_word(std::uint32_t s, std::uint32_t i) const { return flash.read_word(s, i); }
};

params::ParamSet with_kp(double kp) {
  params::ParamSet p = params::kDefaults;
  p.design_kp_v_per_m = kp;
  return p;
}

// Reopens the file as a restarted axis does and loads the boot set.
params::Loaded reboot(const std::string& path) {
  FileParamFlash::detach();
  std::string err;
  CHECK(FileParamFlash::attach(path, err));
  return params::load(FileParamFlash{});
}

}  // namespace

int main() {
  char dir[] = "/tmp/test_file_param_flash.XXXXXX";
  CHECK(mkdtemp(dir) != nullptr);
  const std::string path = std::string(dir) + "/flash.bin";
  std::string err;

  // A new file: created erased, boots the defaults.
  CHECK(FileParamFlash::attach(path, err));
  CHECK(reboot(path).source == params::Source::kDefaults);

  // The number of operations of one store: 1 erase + every record word.
  DyingFlash count;
  CHECK(params::store(count, with_kp(2000.0)) == params::StoreResult::kOk);
  const long ops_per_store = count.ops;
  CHECK(ops_per_store == 1 + static_cast<long>(params::kRecordWords));
  // Old set A (seq 1, slot 0) on the file; then B killed at every point.
  const params::Loaded a = reboot(path);
  CHECK(a.source == params::Source::kSlot0 && a.seq == 1 && a.set.design_kp_v_per_m == 2000.0);
  std::uint8_t image_a[FileParamFlash::kFileBytes];
  {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    CHECK(f != nullptr && std::fread(image_a, 1, sizeof image_a, f) == sizeof image_a);
    std::fclose(f);
  }
  int old_boots = 0, new_boots = 0, other = 0;
  for (long cut = 0; cut <= ops_per_store; ++cut) {
    std::FILE* f = std::fopen(path.c_str(), "wb");  // back to "A only"
    CHECK(f != nullptr && std::fwrite(image_a, 1, sizeof image_a, f) == sizeof image_a);
    std::fclose(f);
    reboot(path);
    DyingFlash dying;
    dying.budget = cut;
    const params::StoreResult r = params::store(dying, with_kp(2100.0));
    CHECK((r == params::StoreResult::kOk) == (cut == ops_per_store));
    const params::Loaded boot = reboot(path);
    if (boot.seq == 1 && boot.set.design_kp_v_per_m == 2000.0 && boot.source == params::Source::kSlot0) ++old_boots;
    else if (boot.seq == 2 && boot.set.design_kp_v_per_m == 2100.0 && boot.source == params::Source::kSlot1) ++new_boots;
    else ++other;
  }
  // The commit word is programmed last: every cut before it boots A, the
  // complete store (and only it) boots B.
  std::printf("store of %ld operations killed after 0..%ld of them: %d boots of the old set, %d of the new, %d other\n",
              ops_per_store, ops_per_store, old_boots, new_boots, other);
  CHECK(other == 0);
  CHECK(old_boots == ops_per_store);
  CHECK(new_boots == 1);

  // The file is the memory image: word 0 of slot 1 (B's magic) read from
  // the bytes equals the driver's word.
  {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    std::uint8_t b[4];
    CHECK(f != nullptr && std::fseek(f, 4L * FileParamFlash::kSectorWords, SEEK_SET) == 0 &&
          std::fread(b, 1, 4, f) == 4);
    std::fclose(f);
    const std::uint32_t w = b[0] | (b[1] << 8) | (b[2] << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
    CHECK(w == FileParamFlash{}.read_word(1, 0));
    CHECK(w != 0xFFFFFFFFu);
  }

  // A file of another size is not a flash image: refused with a reason.
  FileParamFlash::detach();
  const std::string bad = std::string(dir) + "/short.bin";
  std::FILE* f = std::fopen(bad.c_str(), "wb");
  CHECK(f != nullptr && std::fwrite("x", 1, 1, f) == 1);
  std::fclose(f);
  CHECK(!FileParamFlash::attach(bad, err));
  CHECK(err.find("not a flash image") != std::string::npos);

  std::remove(path.c_str());
  std::remove(bad.c_str());
  rmdir(dir);
  return aquaservo::test::finish("test_file_param_flash");
}
