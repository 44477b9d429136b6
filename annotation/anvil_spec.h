// Internal: the part of an ANVIL annotation specification the reader needs:
// per track-spec (by full dotted name), its type, ref and attribute names.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "annotation/xml_parser.h"
#include "mocapdb/status.h"

namespace mocapdb::anvil {

struct TrackSpec {
  std::string type;
  std::string ref;
  std::vector<std::string> attributes;
};

using Spec = std::map<std::string, TrackSpec, std::less<>>;

Result<Spec> ReadSpecFile(const std::filesystem::path& path, const XmlLimits& limits);

// The spec file named by `src` for an .anvil file in `folder` (see
// anvil_reader.h), or NotFound naming what was tried.
Result<std::filesystem::path> FindSpec(std::string_view src, const std::filesystem::path& folder);

}  // namespace mocapdb::anvil
