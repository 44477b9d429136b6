#include "server/routes.h"

#include "presentation/json.h"
#include "server/assets.h"
#include "server/route_handlers.h"

namespace mocapdb::server {
namespace internal {

Response ErrorResponse(const Status& status) {
  Response response;
  switch (status.code()) {
    case Status::Code::kInvalidArgument:
    case Status::Code::kNotSupported:
      response.status = 400;
      break;
    case Status::Code::kNotFound:
      response.status = 404;
      break;
    case Status::Code::kBusy:
      response.status = 503;
      break;
    case Status::Code::kResourceExhausted:
      response.status = 422;
      break;
    default:
      response.status = 500;
  }
  cli::JsonWriter json;
  json.BeginObject();
  json.Key("error");
  json.String(status.message());
  json.EndObject();
  response.body = json.Take();
  return response;
}

QueryBudget ServerQueryBudget(const ServerLimits& limits) {
  QueryBudget budget;
  budget.max_memory_bytes = limits.max_query_memory_bytes;
  budget.max_time = limits.max_query_time;
  return budget;
}

Response JsonResponse(std::string body) {
  Response response;
  response.body = std::move(body);
  return response;
}

}  // namespace internal

namespace {

Response RouteApi(Catalog& catalog, const ServerLimits& limits, const RequestTarget& target) {
  using namespace internal;
  const std::string& path = target.path;
  if (path == "/api/motions") return MotionList(catalog);
  const bool of_result = target.Param("result").has_value();
  if ((path == "/api/skeleton" || path == "/api/frames") && of_result && target.Param("key")) {
    return ErrorResponse(Status::InvalidArgument("give 'key' or 'result', not both"));
  }
  if (path == "/api/results") return ResultList(catalog);
  if (path == "/api/skeleton") {
    return of_result ? ResultSkeleton(catalog, target) : MotionSkeleton(catalog, target);
  }
  if (path == "/api/phases") return MotionPhases(catalog, target);
  if (path == "/api/frames") {
    return of_result ? ResultFrames(catalog, limits, target)
                     : MotionFrames(catalog, limits, target);
  }
  if (path == "/api/channels") return Channels(catalog, target);
  if (path == "/api/query") return Query(catalog, limits, target);
  if (path == "/api/select") return Select(catalog, limits, target);
  if (path == "/api/match") return Match(catalog, limits, target);
  if (path == "/api/features") return MatchableFrames(catalog, target);
  if (path == "/api/export") return Export(catalog, target);
  return ErrorResponse(Status::NotFound("no API route " + path));
}

}  // namespace

Response Route(Catalog& catalog, const ServerLimits& limits, std::string_view method,
               std::string_view target_text) {
  using namespace internal;
  if (method != "GET" && method != "HEAD") {
    Response response = ErrorResponse(Status::InvalidArgument("only GET and HEAD are served"));
    response.status = 405;
    response.headers.emplace_back("Allow", "GET, HEAD");
    return response;
  }
  auto target = ParseTarget(target_text);
  if (!target.ok()) return ErrorResponse(target.status());
  const std::string& path = target->path;

  if (!path.starts_with("/api/")) {
    const Asset* asset = FindAsset(path == "/" ? "/index.html" : path);
    if (asset == nullptr) return ErrorResponse(Status::NotFound("no page asset " + path));
    Response response;
    response.content_type = std::string(asset->content_type);
    response.body = std::string(asset->bytes);
    return response;
  }

  if (Status followed = catalog.Follow(); !followed.ok()) return ErrorResponse(followed);
  Response response = RouteApi(catalog, limits, *target);
  // A rollback is damage: said on every answer given from the older state.
  if (!catalog.db().RejectedNewerState().empty()) {
    response.headers.emplace_back("X-Mocapdb-Rejected-Newer-State", "1");
  }
  return response;
}

bool RunsOnWorker(std::string_view target_text) {
  auto target = ParseTarget(target_text);
  if (!target.ok()) return false;
  const std::string& path = target->path;
  return path == "/api/query" || path == "/api/select" || path == "/api/match" ||
         path == "/api/features" || path == "/api/export";
}

}  // namespace mocapdb::server
