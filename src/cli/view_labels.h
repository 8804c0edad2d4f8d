#pragma once

#include <string>
#include <vector>

namespace trigrasp::cli {

// `trigrasp view [MESH] LABELS.h5 [OPTIONS]` (the arguments after `view`): the page of a labels
// file. trigrasp-label runs it as `trigrasp-label --view ARGS`.
int RunLabelView(const std::vector<std::string>& argv);

}  // namespace trigrasp::cli
