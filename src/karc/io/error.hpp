// Bad input is reported as one line "FILE:LINE: FIELD: what is wrong"; the CLI maps it to exit 2.
#pragma once

#include "karc/util/text.hpp"

#include <stdexcept>
#include <string>

namespace karc {

class InputError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// "file:line: field: message" (line omitted when 0).
[[noreturn]] void inputError(const std::string &file, int line, const std::string &field, const std::string &message);

/// Write `content` to `path` whole or not at all (temporary file, then rename). When
/// `path` is a symbolic link its final target is written and the link kept.
void writeFileAtomic(const std::string &path, const std::string &content);

/// Before any work: InputError "path: option: ..." unless writeFileAtomic(path) can
/// succeed now (the directory takes a new file, path is not a directory).
void checkWritable(const std::string &path, const std::string &option);

/// Whether two paths name the same file once symbolic links are followed (also when
/// neither exists yet).
bool sameFile(const std::string &a, const std::string &b);

} // namespace karc
