#pragma once
// The one place the apps turn exceptions into messages and exit codes:
// bad input (embed::InputError, whose message names file and element) exits
// 2, anything else is an internal error and exits 4. Every app documents
// these two codes in its --help.
#include "embed/errors.hpp"

#include <exception>
#include <iostream>

namespace apps {

template <class Body>
int report_errors(Body&& body) {
  try {
    return body();
  } catch (const embed::InputError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << '\n';
    return 4;
  }
}

}  // namespace apps
