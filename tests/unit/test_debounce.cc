// The supervisor's debounce (persistence.h) against its stated arithmetic:
// +2 per violating tick, -1 per clean tick (floor 0), tripped while the
// count is at 2 x debounce. Written to kill the mutation survivor that
// turned "count + 2 >= top" into "count - 2 >= top" (docs/mutation.md):
// every figure below follows from the rule by hand.
//  - a steady violation trips at exactly its debounce-th tick (1, 3, 10);
//  - one violating tick in three never trips (net 0 per cycle: 2 up, 2 down);
//  - one violating tick in two does (net +1 per cycle): with debounce 3 at
//    the 5th violating tick, count 2,1,3,2,4,3,5,4,6;
//  - tripped, a clean tick un-trips it (count 2d - 1) and clear() restarts.
#include <cstdint>
#include <initializer_list>

#include "aquaservo/supervisor/persistence.h"
#include "check.h"

using aquaservo::supervisor::Persistence;

int main() {
  for (std::uint16_t d : {1, 3, 10}) {
    Persistence p;
    for (std::uint16_t k = 1; k <= d; ++k) CHECK(p.update(true, d) == (k == d));
    CHECK(p.count == 2 * d);
    CHECK(p.update(true, d) && p.count == 2 * d);  // capped at the top
  }
  {
    Persistence p;
    for (int cycle = 0; cycle < 100; ++cycle) {
      CHECK(!p.update(true, 3));
      CHECK(!p.update(false, 3));
      CHECK(!p.update(false, 3));
    }
    CHECK(p.count == 0);
  }
  {
    Persistence p;
    const std::uint16_t expect[] = {2, 1, 3, 2, 4, 3, 5, 4, 6};
    for (int i = 0; i < 9; ++i) {
      const bool tripped = p.update(i % 2 == 0, 3);
      CHECK(p.count == expect[i]);
      CHECK(tripped == (i == 8));
    }
    CHECK(!p.update(false, 3) && p.count == 5);
    p.clear();
    CHECK(p.count == 0 && !p.update(true, 3) && p.count == 2);
  }
  return aquaservo::test::finish("test_debounce");
}
