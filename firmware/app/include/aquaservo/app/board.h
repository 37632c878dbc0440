// The board contract as the target application sees it. It is defined in
// the HAL (aquaservo/hal/board_concept.h) so that backends can check
// themselves against it and call the tick entry without including the
// application; the names are re-exported here for the application.
#pragma once

#include "aquaservo/hal/board_concept.h"

namespace aquaservo::app {

/// Entry point of the tick path (defined by the application, called by a
/// board's sampling interrupt or the link); see hal/board_concept.h.
using hal::aquaservo_on_tick;

/// A board = a loop backend plus the services the target application needs.
template <class B>
concept Board = hal::Board<B>;

}  // namespace aquaservo::app
