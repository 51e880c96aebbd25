// The state a run starts from, checked before the first step. A start the engine cannot
// integrate is refused with what is wrong with it, instead of surfacing a step later as an
// "unstable time step" whose advice no time step can follow.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/bodies.h"
#include "core/wall.h"

namespace demcal {

// Refused (std::runtime_error naming the particle ids and the wall):
// - a position, velocity or radius that is not finite;
// - two particles of different bodies overlapping by more than `overlap_limit` of the smaller
//   radius (the runaway guard's own limit: the first step would stop there);
// - a particle wholly behind a plane wall (walls push from their inner side only, so it would
//   fall through without a word), or overlapping any free-standing wall beyond the limit.
// Returned as warnings: overlaps between 5% of the smaller radius and the limit.
// Faces carried by clumps are placed by the clump and are not checked here.
struct StartStateError : std::runtime_error {
  StartStateError(const std::string& what, std::vector<std::int64_t> ids, std::string wall_name = "")
      : std::runtime_error(what), particles(std::move(ids)), wall(std::move(wall_name)) {}
  std::vector<std::int64_t> particles;  // the ids concerned
  std::string wall;                     // the wall concerned, if any
};

template <int D>
std::vector<std::string> check_start_state(const Particles<D>& p, const std::vector<Wall<D>>& walls, double overlap_limit);

}  // namespace demcal
