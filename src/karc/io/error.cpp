#include "karc/io/error.hpp"

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace karc {

void inputError(const std::string &file, int line, const std::string &field, const std::string &message) {
  std::string s = file;
  if (line > 0) {
    s += ':';
    s += std::to_string(line);
  }
  s += ": ";
  if (!field.empty())
    s += field + ": ";
  s += message;
  // The message quotes file content; keep it on one line whatever that content is.
  std::string out;
  for (char ch : s) {
    if (ch == '\n')
      out += "\\n";
    else if (ch == '\r')
      out += "\\r";
    else if (static_cast<unsigned char>(ch) < 0x20)
      out += ' ';
    else
      out += ch;
  }
  throw InputError(out);
}

namespace {

namespace fs = std::filesystem;

/// Where writing `path` lands: the final target of a chain of symbolic links, else path.
fs::path writeTarget(const std::string &path) {
  fs::path p(path);
  for (int hops = 0; hops < 40; ++hops) {
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(p, ec)))
      return p;
    const fs::path to = fs::read_symlink(p, ec);
    if (ec)
      return p;
    p = to.is_absolute() ? to : p.parent_path() / to;
  }
  return p; // a loop of links: writing it fails with the system's message
}

fs::path tempFor(const fs::path &target, const char *what) {
  return target.parent_path() / (".tmp." + target.filename().string() + "." + std::to_string(getpid()) + what);
}

} // namespace

void writeFileAtomic(const std::string &path, const std::string &content) {
  const fs::path target = writeTarget(path);
  const fs::path tmp = tempFor(target, "");
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw std::runtime_error(path + ": cannot write");
    out << content;
    out.flush();
    if (!out) {
      out.close();
      fs::remove(tmp);
      throw std::runtime_error(path + ": write failed");
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp);
    throw std::runtime_error(path + ": cannot write: " + ec.message());
  }
}

void checkWritable(const std::string &path, const std::string &option) {
  if (path.empty())
    inputError("''", 0, option, "empty file name");
  const fs::path target = writeTarget(path);
  std::error_code ec;
  if (fs::is_directory(target, ec))
    inputError(path, 0, option, "is a directory, not a file");
  // A real probe, as the write will do it: permissions alone do not tell (root, read-only
  // file systems, missing directories).
  const fs::path probe = tempFor(target, ".probe");
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0)
    inputError(path, 0, option, std::string("cannot write: ") + std::strerror(errno));
  ::close(fd);
  fs::remove(probe, ec);
}

bool sameFile(const std::string &a, const std::string &b) {
  const fs::path ta = writeTarget(a), tb = writeTarget(b);
  std::error_code ea, eb;
  if (fs::exists(ta, ea) && fs::exists(tb, eb))
    return fs::equivalent(ta, tb, ea);
  return fs::weakly_canonical(ta, ea) == fs::weakly_canonical(tb, eb);
}

} // namespace karc
