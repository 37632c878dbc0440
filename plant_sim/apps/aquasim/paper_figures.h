// Every figure `aquasim paper` writes, as panels before rendering: the
// command renders them, tests/sil/test_figures.cc checks them
// (plant_sim::check_figure) without going through the SVG text.
#pragma once

#include <string>
#include <vector>

#include "aquaservo/plant_sim/svg.h"
#include "noise_study.h"
#include "paper_motion.h"
#include "paper_table.h"

namespace aquaservo::aquasim {

using plant_sim::Figure;

/// Figs. 1-25 (with 6b and 23b) from the runs of `aquasim paper`.
std::vector<Figure> paper_figures(const PaperRuns& runs, const NoiseStudy& noise, const MotionRuns& moves);

}  // namespace aquaservo::aquasim
