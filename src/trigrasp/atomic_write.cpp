#include "trigrasp/atomic_write.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "trigrasp/error.h"

namespace trigrasp {
namespace {

// " (No space left on device)", or "" when the C library said nothing.
std::string Why(int error) {
  return error == 0 ? std::string() : " (" + std::string(std::strerror(error)) + ")";
}

}  // namespace

std::string ResolveOutputPath(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code error;
  fs::path p = path;
  for (int hops = 0; fs::is_symlink(p, error); ++hops) {
    if (hops == 40) throw InputError(path + ": too many levels of symbolic links");
    const fs::path target = fs::read_symlink(p, error);
    if (error) throw InputError(path + ": cannot follow the symbolic link");
    p = target.is_relative() ? p.parent_path() / target : target;
  }
  if (fs::is_directory(p, error))
    throw InputError(path + (p == fs::path(path) ? ": is a directory" : ": links to a directory"));
  return p.string();
}

void ReplaceFileAtomically(const std::string& requested,
                           const std::function<void(const std::string& temporary)>& write) {
  const std::string path = ResolveOutputPath(requested);
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  try {
    write(temporary);
  } catch (...) {
    std::remove(temporary.c_str());
    throw;
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const int error = errno;
    std::remove(temporary.c_str());
    throw InputError(path + ": cannot rename the temporary file into place" + Why(error));
  }
}

void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  ReplaceFileAtomically(path, [&](const std::string& temporary) {
    errno = 0;
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path + ": cannot write" + Why(errno));
    write(out);
    out.close();
    if (!out) throw InputError(path + ": write failed" + Why(errno));
  });
}

void WriteFileAtomically(const std::string& path, const std::string& text) {
  WriteFileAtomically(path, [&](std::ostream& out) { out << text; });
}

}  // namespace trigrasp
