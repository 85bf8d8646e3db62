// Simplified FARSITE spread (paper eqs. 2-4, Finney 2004):
//   LB = 0.936 e^{0.2566 U} + 0.461 e^{-0.1548 U} - 0.397   (clamped >= 1)
//   HB = (LB + sqrt(LB^2 - 1)) / (LB - sqrt(LB^2 - 1))
//   c  = (R - R / HB) / 2                                    [m/s]
// U is the mid-flame wind speed (clamped >= 0), R the cell's rate of spread [m/s].
// A front point then moves by dt * c * (sin Theta, cos Theta), Theta clockwise from +y.
#pragma once

#include <algorithm>
#include <cmath>

namespace wildfire {

inline double LengthToBreadth(double wind_speed) {
  const double u = std::max(0.0, wind_speed);
  const double lb = 0.936 * std::exp(0.2566 * u) + 0.461 * std::exp(-0.1548 * u) - 0.397;
  return std::max(1.0, lb);
}

inline double HeadToBack(double lb) {
  const double s = std::sqrt(std::max(0.0, lb * lb - 1.0));
  return (lb + s) / (lb - s);
}

inline double SpreadOffsetRate(double ros_mps, double wind_speed) {
  const double hb = HeadToBack(LengthToBreadth(wind_speed));
  return (ros_mps - ros_mps / hb) / 2.0;
}

}  // namespace wildfire
