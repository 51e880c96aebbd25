// --threads above the machine's hardware threads is capped with a warning: OpenMP threads
// beyond the cores only wait on each other (256 threads on 2 cores made a 0.07 s run take 44 s).
#pragma once

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <string>
#include <thread>

namespace demcal::cli {

// A CLI11 transform for a --threads option (each value of a list alike); 0 is left alone where
// it means "every hardware thread".
inline CLI::Validator cap_to_hardware_threads(const std::string& command) {
  return CLI::Validator(
      [command](std::string& value) {
        const long hw = std::max(1u, std::thread::hardware_concurrency());
        char* end = nullptr;
        const long n = std::strtol(value.c_str(), &end, 10);
        if (end && *end == '\0' && n > hw) {
          fmt::print(stderr, "demcal {}: warning: --threads {} is above the {} hardware threads; using {}\n", command, n, hw, hw);
          value = std::to_string(hw);
        }
        return std::string();
      },
      "", "cap at the hardware threads");
}

}  // namespace demcal::cli
