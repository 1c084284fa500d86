// Bad input is reported as one line "FILE:LINE: FIELD: what is wrong"; the CLI maps it to exit 2.
#pragma once

#include <stdexcept>
#include <string>

namespace karc {

class InputError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// "file:line: field: message" (line omitted when 0).
[[noreturn]] void inputError(const std::string &file, int line, const std::string &field, const std::string &message);

/// Write `content` to `path` whole or not at all (temporary file, then rename).
void writeFileAtomic(const std::string &path, const std::string &content);

/// Shortest text that reads back to exactly the same double.
std::string formatDouble(double v);

} // namespace karc
