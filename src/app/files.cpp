#include "app/files.h"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <vector>

#include <nlohmann/json.hpp>

#include "trigrasp/atomic_write.h"
#include "trigrasp/error.h"

namespace trigrasp::app {

std::string FileHash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  std::uint64_t h = 1469598103934665603ull;
  std::vector<char> buffer(1 << 20);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    for (std::streamsize i = 0; i < in.gcount(); ++i)
      h = (h ^ static_cast<unsigned char>(buffer[i])) * 1099511628211ull;
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

void WriteResult(const std::string& path, const std::string& text) {
  if (path.empty() || path == "-") {
    std::cout << text;
    std::cout.flush();
    return;
  }
  // Only a file that holds a result (or nothing) is replaced.
  std::ifstream in(ResolveOutputPath(path), std::ios::binary);
  std::string line;
  if (in && std::getline(in, line) && line.find_first_not_of(" \t\r") != std::string::npos) {
    in.seekg(0);
    const auto whole = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
    const auto first = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    const bool result = (whole.is_object() && whole.contains("planner")) ||
                        (first.is_object() && first.contains("seed"));
    if (!result)
      throw InputError(path +
                       ": is not a trigrasp result; refusing to overwrite it (use another "
                       "--out)");
  }
  WriteFileAtomically(path, text);
}

}  // namespace trigrasp::app
