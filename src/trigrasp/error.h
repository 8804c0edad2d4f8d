#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace trigrasp {

// Bad input from a caller (a file, an option, a record). The message names the offending value
// and is what the command line prints after "trigrasp: error: ".
class InputError : public std::invalid_argument {
 public:
  explicit InputError(const std::string& what) : std::invalid_argument(what) {}
};

// Bad input that one option is to blame for, where the library cannot tell before it is used
// (a torque scale out of range for this mesh): what() is the library's message, option() the
// option's field ("torque_scale"), so that a command line or a binding can name the option in
// its own spelling without reading the message.
class OptionError : public InputError {
 public:
  OptionError(std::string option, const std::string& what)
      : InputError(what), option_(std::move(option)) {}
  const std::string& option() const { return option_; }

 private:
  std::string option_;
};

}  // namespace trigrasp
