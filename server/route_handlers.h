// Internal to server/: the handlers behind Route(), one per API endpoint, and
// the error response they share.
#pragma once

#include <span>
#include <string_view>

#include "mocapdb/motion.h"
#include "mocapdb/phase_query.h"
#include "mocapdb/quaternion.h"
#include "mocapdb/skeleton.h"
#include "mocapdb/status.h"
#include "server/catalog.h"
#include "server/limits.h"
#include "server/routes.h"
#include "server/url.h"

namespace mocapdb::server::internal {

// {"error": message} with the HTTP status for the Status code.
Response ErrorResponse(const Status& status);
Response JsonResponse(std::string body);
// The budget of every phase query the server evaluates (ServerLimits).
QueryBudget ServerQueryBudget(const ServerLimits& limits);

// motion_routes.cc
// The /api/skeleton body of a skeleton named `key`.
Response SkeletonResponse(std::string_view key, uint32_t frame_count, double frame_time,
                          const Skeleton& skeleton);
// The `start` and `end` parameters of /api/frames over `frame_count` frames of
// `name`, checked against the limits.
Result<FrameRange> RequestedFrames(const ServerLimits& limits, const RequestTarget& target,
                                   uint32_t frame_count, std::string_view name);
// The /api/frames body: `range.size()` frames of `joints` rotations and a root.
Response FramesResponse(FrameRange range, uint32_t joints, std::span<const Quat> rotations,
                        std::span<const Vec3> root);
Response MotionList(const Catalog& catalog);
Response MotionSkeleton(const Catalog& catalog, const RequestTarget& target);
Response MotionPhases(const Catalog& catalog, const RequestTarget& target);
Response MotionFrames(const Catalog& catalog, const ServerLimits& limits,
                      const RequestTarget& target);

// query_routes.cc
Response Channels(const Catalog& catalog, const RequestTarget& target);
Response Query(const Catalog& catalog, const ServerLimits& limits, const RequestTarget& target);
Response Select(const Catalog& catalog, const ServerLimits& limits, const RequestTarget& target);

// result_routes.cc: the synthesized results given to `serve --result`.
Response ResultList(const Catalog& catalog);
Response ResultSkeleton(const Catalog& catalog, const RequestTarget& target);
Response ResultFrames(const Catalog& catalog, const ServerLimits& limits,
                      const RequestTarget& target);

// match_routes.cc (not const: the Catalog opens its pose index on first use)
Response Match(Catalog& catalog, const ServerLimits& limits, const RequestTarget& target);
// Which frames of a motion /api/match can start from (its complete feature frames).
Response MatchableFrames(Catalog& catalog, const RequestTarget& target);

// export_routes.cc: a motion or result as a file to download, by `format`.
Response Export(const Catalog& catalog, const RequestTarget& target);

}  // namespace mocapdb::server::internal
