#include "fzm/navigator/platform.hpp"

#include <cmath>

namespace fzm::navigator {

NavigatorParams for_platform(NavigatorParams params, const PlatformDescription& platform,
                             const std::string& source) {
  const double r = platform.sensor_ring_radius_m;
  if (!std::isfinite(r) || r <= 0.0) {
    throw ParamError(
        source, 0, "footprint_radius_m",
        "the robot description's sensor ring radius must be finite and positive, got " + std::to_string(r));
  }
  params.footprint_radius_m = r;
  return params;
}

bool differs(const NavigatorParams& params, const PlatformDescription& platform) noexcept {
  return params.footprint_radius_m != platform.sensor_ring_radius_m;
}

}  // namespace fzm::navigator
