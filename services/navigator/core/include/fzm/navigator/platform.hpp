#pragma once
/// @file
/// What the robot description (fzm/sim/robot_description, docs/topics.md)
/// tells the navigator about the robot it drives, so that it need not guess:
/// a replacement simulator or a real robot's driver publishes the same.

#include <string>

#include "fzm/navigator/params.hpp"

namespace fzm::navigator {

/// The part of a mobile robot's description the navigator uses.
struct PlatformDescription {
  double sensor_ring_radius_m = 0.0;  ///< readings are clearances from this ring
};

/// `params` for a robot whose description is known: the described sensor
/// ring replaces footprint_radius_m (the parameter file's value stays the
/// fallback for a simulator that publishes no description). Throws
/// ParamError (field "footprint_radius_m", file `source`) when the described
/// radius is not finite and positive.
NavigatorParams for_platform(NavigatorParams params, const PlatformDescription& platform,
                             const std::string& source);

/// Whether applying `platform` changes anything in `params` (for the log).
bool differs(const NavigatorParams& params, const PlatformDescription& platform) noexcept;

}  // namespace fzm::navigator
