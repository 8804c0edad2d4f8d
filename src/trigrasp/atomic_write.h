#pragma once

#include <functional>
#include <iosfwd>
#include <string>

namespace trigrasp {

// Writing a file so that an interrupted or failed write never leaves half of it: `path` holds
// either what it held before or everything that was written. The new content goes to a temporary
// file in the same folder (PATH.tmp.PID, so that the rename stays on one file system), which is
// renamed over `path` once it is complete. On every failure the temporary is removed and an
// InputError "PATH: why" is thrown (an exception from the caller's writer is rethrown as it is).
// The data is not fsync'ed: this guards against a crashed or killed run, not a power cut.

// A write to `path` goes through symbolic links: the file it replaces is the final target
// (created if absent). Writing to a directory, or to a link to one, is refused.

// The file a write to `path` replaces; throws InputError for a directory or a loop of links.
std::string ResolveOutputPath(const std::string& path);

// Writes `text` to `path`.
void WriteFileAtomically(const std::string& path, const std::string& text);

// Writes what `write` puts into the stream.
void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// For writers that open the file themselves by name (e.g. PCL's): `write` creates the file named
// `temporary` and throws InputError when it cannot.
void ReplaceFileAtomically(const std::string& path,
                           const std::function<void(const std::string& temporary)>& write);

}  // namespace trigrasp
