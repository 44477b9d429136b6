// The skeleton blob of spec/format.md section 3.9: serialized once per
// distinct skeleton, decoded on first use. Internal to engine/.
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mocapdb/skeleton.h"
#include "mocapdb/status.h"

namespace mocapdb::internal {

// The blob of `skeleton`; equal skeletons give equal blobs.
std::vector<std::byte> EncodeSkeleton(const Skeleton& skeleton);

// Decodes a blob; every length is checked against the bytes left before
// anything is allocated for it. `where` prefixes error messages.
Result<std::shared_ptr<const Skeleton>> DecodeSkeleton(std::span<const std::byte> blob,
                                                       const std::string& where);

}  // namespace mocapdb::internal
