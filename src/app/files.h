#pragma once

// What the commands know of files: an input's content hash, and writing a result where a
// result (or nothing) was.

#include <string>

namespace trigrasp::app {

// FNV-1a (64 bits) of a file's bytes as 16 hex digits; "" when it cannot be read. What a batch's
// provenance and a record's mesh_hash say of an input file.
std::string FileHash(const std::string& path);

// Writes `text` to `path` atomically (a temporary name in the same folder, then a rename; through
// a symbolic link to its target), or to stdout when path is empty or "-". Only a file that holds a
// trigrasp result (a record, or JSON Lines of records) or nothing is replaced: InputError
// "PATH: is not a trigrasp result; refusing to overwrite it (use another --out)" otherwise.
void WriteResult(const std::string& path, const std::string& text);

}  // namespace trigrasp::app
