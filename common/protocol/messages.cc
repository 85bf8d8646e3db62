#include "protocol/messages.h"

#include "model/coverage.h"

namespace wildfire {

void SetFootprint(const Camera& cam, StateMsg* m) {
  const Fov f = FovOf(cam, m->state.p);
  m->fov_half_x_m = 0.5 * (f.x1 - f.x0);
  m->fov_half_y_m = 0.5 * (f.y1 - f.y0);
}

}  // namespace wildfire
