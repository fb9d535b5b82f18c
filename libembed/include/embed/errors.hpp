#pragma once
// Exceptions for problems a user can cause. Internal invariants use assert.
#include <stdexcept>
#include <string>

namespace embed {

/// Input that cannot be used: unreadable, malformed or topologically invalid.
/// The message names the file and the offending element.
class InputError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

}  // namespace embed
