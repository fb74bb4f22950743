// Error types shared by the library and the command-line tool.
#pragma once

#include <stdexcept>
#include <string>

namespace hrimpact {

/// Bad user input (a file, a field, a flag). The message is one line and already names
/// the place ("params.toml:3:1: unknown parameter 'Kx' (expected one of ...)").
/// The command-line tool prints it as "hrimpact: <message>" and exits with code 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace hrimpact
