// Input a reader refused (a file, a table or an option): the message names where and what was
// expected, and the command line exits with code 2 before any work starts.
#pragma once

#include <stdexcept>

namespace demcal {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace demcal
