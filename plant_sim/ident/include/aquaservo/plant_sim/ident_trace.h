// Reading the measured position and the applied valve voltage back from a
// trace CSV as `aquasim run` and `aquasim identify-run` write it
// (header t,r,y,x1,x2,x3,xh1,xh2,xh3,u; PIL and a board give the same).
#pragma once

#include <istream>
#include <string>
#include <vector>

namespace aquaservo::plant_sim {

/// The columns identify() needs.
struct IdentData {
  std::vector<double> y_m;  ///< measured position, metres
  std::vector<double> u_v;  ///< applied valve voltage, volts
  double ts_s = 0.0;        ///< sample period, from the t column
};

/// Parses the CSV: a header naming at least t, y and u, then one row per
/// tick with a uniform t step (1e-9 relative). On any problem returns
/// false with a one-line reason naming the line.
bool read_ident_csv(std::istream& in, IdentData& out, std::string& error);

}  // namespace aquaservo::plant_sim
