#pragma once

#include <stdexcept>
#include <string>

namespace trigrasp {

// Bad input from a caller (a file, an option, a record). The message names the offending value
// and is what the command line prints after "trigrasp: error: ".
class InputError : public std::invalid_argument {
 public:
  explicit InputError(const std::string& what) : std::invalid_argument(what) {}
};

}  // namespace trigrasp
