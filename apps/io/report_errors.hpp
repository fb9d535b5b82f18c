#pragma once
// The one place the apps turn exceptions into messages and exit codes: a
// command line CLI11 refuses exits 1 (--help 0), bad input (embed::InputError,
// whose message names file and element) exits 2, anything else is an
// internal error and exits 4. Every app documents these codes in its --help.
#include "embed/errors.hpp"

#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>
#include <optional>

namespace apps {

/// The exit code once CLI11 has printed the help (0) or a usage error (1);
/// nullopt when the command line is fine.
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 1;
  }
  return std::nullopt;
}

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
