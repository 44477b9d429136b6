// /api/match (spec/http.md): motion matching, the frames of the database whose
// pose features best continue KEY@FRAME, through the Catalog's PoseIndex, with
// `mocapdb match --json`'s shape. k and the search time are bounded by
// ServerLimits; every parameter error is a 400 naming the parameter. With
// `group`, runs of neighbouring frames of one motion count once.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "mocapdb/feature_store.h"
#include "mocapdb/phase_query.h"
#include "mocapdb/pose_index.h"
#include "presentation/args.h"
#include "presentation/json.h"
#include "presentation/json_shapes.h"
#include "presentation/select_args.h"
#include "server/match_grouping.h"
#include "server/route_handlers.h"

namespace mocapdb::server::internal {
namespace {

// The parameter `name` as an unsigned number no larger than `max`, or
// `fallback` when absent.
Result<uint64_t> UnsignedParam(const RequestTarget& target, const char* name, uint64_t fallback,
                               uint64_t max) {
  const std::optional<std::string> text = target.Param(name);
  if (!text) return fallback;
  MOCAPDB_ASSIGN_OR_RETURN(uint64_t value, cli::ParseUnsigned(*text, name));
  if (value > max) {
    return Status::InvalidArgument(std::string(name) + " " + *text + ": at most " +
                                   std::to_string(max));
  }
  return value;
}

// The search's time budget in microseconds: `budget` (500us, 2ms, 1.5s), or
// `budget_us`, its old spelling, or `fallback` without either.
Result<uint64_t> BudgetParam(const RequestTarget& target, uint64_t fallback) {
  if (const std::optional<std::string> text = target.Param("budget")) {
    MOCAPDB_ASSIGN_OR_RETURN(cli::Microseconds budget, cli::ParseDuration(*text, "budget"));
    return cli::WholeMicroseconds(budget);
  }
  return UnsignedParam(target, "budget_us", fallback, UINT64_MAX);
}

// PoseSearchOptions from the request, except the query vector.
Status ParseMatchOptions(const Catalog& catalog, const ServerLimits& limits,
                         const RequestTarget& target, const cli::MotionPoint& after,
                         PoseSearchOptions* options) {
  MOCAPDB_ASSIGN_OR_RETURN(uint64_t k, UnsignedParam(target, "k", 5, limits.max_match_results));
  if (k == 0) return Status::InvalidArgument("k 0: must be at least 1");
  MOCAPDB_ASSIGN_OR_RETURN(uint64_t near, UnsignedParam(target, "exclude_near", 10, UINT32_MAX));
  MOCAPDB_ASSIGN_OR_RETURN(uint64_t margin, UnsignedParam(target, "end_margin", 0, UINT32_MAX));
  const uint64_t limit_us = static_cast<uint64_t>(limits.max_match_time.count());
  MOCAPDB_ASSIGN_OR_RETURN(uint64_t budget_us, BudgetParam(target, limit_us));
  options->k = k;
  options->end_margin = static_cast<uint32_t>(margin);
  // Never longer than the server allows: a bigger budget is cut, not refused.
  options->budget = std::chrono::microseconds(std::min(budget_us, limit_us));
  if (const std::optional<std::string> bias = target.Param("bias")) {
    MOCAPDB_ASSIGN_OR_RETURN(double value, cli::ParseDouble(*bias, "bias"));
    MOCAPDB_RETURN_IF_ERROR(CheckContinuationBias(value, "bias"));
    options->continuation_bias = static_cast<float>(value);
  }
  if (const std::optional<std::string> query = target.Param("query")) {
    MOCAPDB_ASSIGN_OR_RETURN(PhaseQuery parsed, PhaseQuery::Parse(*query, catalog.index()));
    options->filter = std::move(parsed);
    options->filter_budget = ServerQueryBudget(limits);
  }
  const uint32_t frame = *after.frame;
  const uint32_t first = frame > near ? frame - static_cast<uint32_t>(near) : 0;
  const uint32_t end =
      static_cast<uint32_t>(std::min<uint64_t>(uint64_t{frame} + near + 1, UINT32_MAX));
  options->excluded.push_back({after.key, {first, end}});
  options->current = PoseLocation{after.key, frame};
  return Status::Ok();
}

// The most frames apart `group` may ask to count as one run.
constexpr uint64_t kMaxGroupWindow = 100;

}  // namespace

Response Match(Catalog& catalog, const ServerLimits& limits, const RequestTarget& target) {
  const std::optional<std::string> after_text = target.Param("after");
  if (!after_text) {
    return ErrorResponse(Status::InvalidArgument("the parameter 'after' (KEY@FRAME) is required"));
  }
  auto after = cli::ParseMotionPoint(*after_text);
  if (!after.ok()) return ErrorResponse(after.status());
  if (!after->frame) {
    return ErrorResponse(
        Status::InvalidArgument("after '" + *after_text + "': expected KEY@FRAME"));
  }
  if (auto motion = catalog.db().Find(after->key); !motion.ok()) {
    return ErrorResponse(motion.status());
  }
  PoseSearchOptions options;
  if (Status parsed = ParseMatchOptions(catalog, limits, target, *after, &options); !parsed.ok()) {
    return ErrorResponse(parsed);
  }
  auto group = UnsignedParam(target, "group", 0, kMaxGroupWindow);
  if (!group.ok()) return ErrorResponse(group.status());
  const size_t k = options.k;
  const uint32_t window = static_cast<uint32_t>(*group);
  if (window > 0) options.k = MatchesToGroup(k, window);
  auto index = catalog.Poses();
  if (!index.ok()) return ErrorResponse(index.status());
  auto features = (*index)->StoredFeatures(after->key, *after->frame);
  if (!features.ok()) return ErrorResponse(features.status());

  const auto start = std::chrono::steady_clock::now();
  auto result = (*index)->Search(*features, options);
  const double search_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  if (!result.ok()) return ErrorResponse(result.status());
  if (window > 0) result->matches = GroupNeighbours(result->matches, window, k);

  cli::JsonWriter json;
  json.BeginObject();
  json.Key("matches");
  json.BeginArray();
  for (const PoseMatch& match : result->matches) {
    json.BeginObject();
    cli::WriteMatchFields(json, match);
    Status parts = cli::WriteCostParts(json, **index, *features, match, options);
    if (!parts.ok()) return ErrorResponse(parts);
    json.EndObject();
  }
  json.EndArray();
  cli::WriteMatchTotals(json, *result, search_us, std::nullopt, (*index)->left_out());
  json.Key("group");
  json.Uint(window);
  json.EndObject();
  return JsonResponse(json.Take());
}

Response MatchableFrames(Catalog& catalog, const RequestTarget& target) {
  const std::optional<std::string> key = target.Param("key");
  if (!key) return ErrorResponse(Status::InvalidArgument("the parameter 'key' is required"));
  auto motion = catalog.db().Find(*key);
  if (!motion.ok()) return ErrorResponse(motion.status());
  cli::JsonWriter json;
  json.BeginObject();
  json.Key("key");
  json.String(*key);
  auto index = catalog.Poses();
  if (!index.ok() && !index.status().IsNotFound()) return ErrorResponse(index.status());
  json.Key("features");
  if (!index.ok()) {
    json.Null();
    json.Key("reason");
    json.String(index.status().message());
  } else {
    auto stored = ReadMotionFeatures(catalog.db(), *motion, (*index)->schema());
    if (!stored.ok()) return ErrorResponse(stored.status());
    json.BeginObject();
    json.Key("dimensions");
    json.Uint(stored->dimensions);
    json.Key("first_complete");
    json.Uint(stored->first_complete);
    json.Key("complete_count");
    json.Uint(stored->complete_count);
    json.EndObject();
  }
  json.EndObject();
  return JsonResponse(json.Take());
}

}  // namespace mocapdb::server::internal
