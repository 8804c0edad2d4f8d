#pragma once

// `trigrasp view`: a result on its mesh as one self-contained HTML page. The records it reads
// (one, or one of a JSON Lines file by its seed), the check that a record was made on the mesh,
// and the page's data; the page runs the viewer's script (src/viewer), which the caller reads.

#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "app/mesh_input.h"
#include "app/options.h"

namespace trigrasp::app {

struct ViewOptions {
  std::string out;                       // the page; "" for RESULT with .html for its extension
  std::optional<std::uint64_t> episode;  // the record of this seed, of a JSON Lines RESULT
};

// `trigrasp view`'s options, bound to *options.
OptionTable ViewTable(ViewOptions* options);

// The record the file at `path` holds: its one record, or the one of seed `episode` of its JSON
// Lines (required when it holds several). Throws InputError "PATH: why" for a file that is not a
// trigrasp result.
nlohmann::json ReadResultRecord(const std::string& path,
                                const std::optional<std::uint64_t>& episode);

// Throws InputError naming the difference when `record` was made on another mesh than `input`
// (its mesh_hash, or when it has none its triangle count and its contacts' positions).
void CheckSameMesh(const nlohmann::json& record, const MeshInput& input,
                   const std::string& result_path);

// The page's data: the mesh, the contacts, the paths, the jaw, the panel and the camera.
nlohmann::json PageData(const nlohmann::json& record, const MeshInput& input,
                        const std::string& result_path);

// The HTML page of `data` with the viewer's script `bundle` inlined.
std::string ViewPage(const nlohmann::json& data, const std::string& bundle);

// Where a page goes by default: RESULT with .html for its extension.
std::string DefaultPagePath(const std::string& result_path);

// Writes the page to `path` atomically; only a page of trigrasp view (or nothing) is replaced.
void WriteViewPage(const std::string& path, const std::string& page);

// The text of a file; InputError "PATH: cannot read WHAT (why)" when it cannot be read.
std::string ReadFileText(const std::string& path, const std::string& what);

}  // namespace trigrasp::app
