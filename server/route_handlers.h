// Internal to server/: the handlers behind Route(), one per API endpoint, and
// the error response they share.
#pragma once

#include "mocapdb/status.h"
#include "server/catalog.h"
#include "server/limits.h"
#include "server/routes.h"
#include "server/url.h"

namespace mocapdb::server::internal {

// {"error": message} with the HTTP status for the Status code.
Response ErrorResponse(const Status& status);
Response JsonResponse(std::string body);

// motion_routes.cc
Response MotionList(const Catalog& catalog);
Response MotionSkeleton(const Catalog& catalog, const RequestTarget& target);
Response MotionPhases(const Catalog& catalog, const RequestTarget& target);
Response MotionFrames(const Catalog& catalog, const ServerLimits& limits,
                      const RequestTarget& target);

// query_routes.cc
Response Channels(const Catalog& catalog, const RequestTarget& target);
Response Query(const Catalog& catalog, const ServerLimits& limits, const RequestTarget& target);
Response Select(const Catalog& catalog, const RequestTarget& target);

// match_routes.cc (not const: the Catalog opens its pose index on first use)
Response Match(Catalog& catalog, const ServerLimits& limits, const RequestTarget& target);
// Which frames of a motion /api/match can start from (its complete feature frames).
Response MatchableFrames(Catalog& catalog, const RequestTarget& target);

}  // namespace mocapdb::server::internal
