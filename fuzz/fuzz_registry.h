// The targets linked into demcal_fuzz_replay (fuzz_target.h), by name.
#pragma once

#include <map>
#include <string>

#include "fuzz/fuzz_target.h"

namespace demcal::fuzz {
std::map<std::string, TargetFunction>& registry();
}
