// /api/channels, /api/query and /api/select (spec/http.md): the phase index,
// PhaseQuery and Algorithm 1, with the command's parsing, errors and shapes;
// /api/select leaves out the current motion's own segment unless asked.
#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "mocapdb/candidate_source.h"
#include "mocapdb/motion_store.h"
#include "mocapdb/selector.h"
#include "presentation/args.h"
#include "presentation/json_shapes.h"
#include "presentation/select_args.h"
#include "server/own_segment_filter.h"
#include "server/route_handlers.h"

namespace mocapdb::server::internal {
namespace {

// `query`, or `q`, its old spelling (spec/http.md, "Renamed").
std::optional<std::string> QueryParam(const RequestTarget& target) {
  std::optional<std::string> text = target.Param("query");
  return text ? text : target.Param("q");
}

Result<PhaseQuery> ParseQueryParam(const Catalog& catalog, const RequestTarget& target) {
  const std::optional<std::string> text = QueryParam(target);
  if (!text) return Status::InvalidArgument("the parameter 'query' (a phase query) is required");
  return PhaseQuery::Parse(*text, catalog.index());
}

// The parameters of /api/select as `mocapdb select` options, so that the same
// parser checks them and its errors name the same options. The old spellings
// (q, mode, budget_us) come first, so that the new ones win when both are given.
std::vector<std::string> SelectArguments(const RequestTarget& target) {
  static constexpr std::pair<const char*, const char*> kNames[] = {
      {"q", "--query"},       {"mode", "--pick"},    {"budget_us", "--budget-us"},
      {"after", "--after"},   {"query", "--query"},  {"threshold", "--threshold"},
      {"window", "--window"}, {"pick", "--pick"},    {"k", "--k"},
      {"band", "--band"},     {"budget", "--budget"}};
  std::vector<std::string> argv;
  for (const auto& [param, option] : kNames) {
    if (auto value = target.Param(param)) {
      argv.emplace_back(option);
      argv.push_back(*value);
    }
  }
  return argv;
}

}  // namespace

Response Channels(const Catalog& catalog, const RequestTarget& target) {
  std::optional<uint32_t> motion;
  if (const std::optional<std::string> key = target.Param("key")) {
    motion = catalog.index().FindMotion(*key);
    if (!motion) return ErrorResponse(Status::NotFound("no phases for motion key '" + *key + "'"));
  }
  cli::JsonWriter json;
  cli::WritePhaseDictionary(json, catalog.index(), motion);
  return JsonResponse(json.Take());
}

Response Query(const Catalog& catalog, const ServerLimits& limits, const RequestTarget& target) {
  auto query = ParseQueryParam(catalog, target);
  if (!query.ok()) return ErrorResponse(query.status());
  uint64_t limit = limits.max_query_hits;
  if (const std::optional<std::string> text = target.Param("limit")) {
    auto parsed = cli::ParseUnsigned(*text, "limit");
    if (!parsed.ok()) return ErrorResponse(parsed.status());
    limit = std::min<uint64_t>(*parsed, limit);
  }
  // One more than asked for, to say whether the list was cut.
  auto hits = Evaluate(catalog.index(), *query, limit + 1, ServerQueryBudget(limits));
  if (!hits.ok()) return ErrorResponse(hits.status());
  const bool truncated = hits->size() > limit;
  if (truncated) hits->pop_back();
  cli::JsonWriter json;
  json.BeginObject();
  json.Key("count");
  json.Uint(hits->size());
  json.Key("truncated");
  json.Bool(truncated);
  json.Key("hits");
  json.BeginArray();
  for (const QueryHit& hit : *hits) cli::WriteQueryHit(json, hit);
  json.EndArray();
  json.EndObject();
  return JsonResponse(json.Take());
}

Response Select(const Catalog& catalog, const ServerLimits& limits, const RequestTarget& target) {
  cli::Args args({}, {"after", "query", "threshold", "window", "pick", "k", "band", "budget"});
  cli::DeclareSelectRenames(&args);
  if (Status parsed = args.Parse(SelectArguments(target)); !parsed.ok()) {
    return ErrorResponse(parsed);
  }
  const std::optional<std::string> include_own = target.Param("include_own");
  if (include_own && *include_own != "0" && *include_own != "1") {
    return ErrorResponse(
        Status::InvalidArgument("include_own '" + *include_own + "': expected 0 or 1"));
  }
  if (!args.Has("after") || !args.Has("query")) {
    return ErrorResponse(
        Status::InvalidArgument("the parameters 'after' and 'query' are required"));
  }
  SelectOptions options;
  if (Status status = cli::ParseSelectOptions(args, &options); !status.ok()) {
    return ErrorResponse(status);
  }
  // Never longer than the server allows: a bigger budget is cut, not refused.
  const uint64_t limit_us = static_cast<uint64_t>(limits.max_select_time.count());
  options.budget_us = std::min(options.budget_us.value_or(limit_us), limit_us);
  auto after = cli::ParseMotionPoint(*args.Value("after"));
  if (!after.ok()) return ErrorResponse(after.status());
  auto current = catalog.db().Find(after->key);
  if (!current.ok()) return ErrorResponse(current.status());

  const auto query_start = std::chrono::steady_clock::now();
  auto query = PhaseQuery::Parse(*args.Value("query"), catalog.index());
  if (!query.ok()) return ErrorResponse(query.status());
  auto cursor = QueryCursor::Open(catalog.index(), *query, ServerQueryBudget(limits));
  if (!cursor.ok()) return ErrorResponse(cursor.status());
  QueryCandidateSource hits(std::move(cursor).value());
  OwnSegmentFilter others(&hits, after->key, after->frame.value_or(current->frame_count()),
                          options.window);
  CandidateSource& source = include_own == "1" ? static_cast<CandidateSource&>(hits) : others;
  const double setup_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - query_start)
          .count();

  DatabaseMotionStore store(catalog.db());
  auto selector = Selector::Create(&store, options);
  if (!selector.ok()) return ErrorResponse(selector.status());
  if (Status set = selector->SetCurrent(*current, after->frame,
                                        FrameMetric::AllJoints(current->joint_count()));
      !set.ok()) {
    return ErrorResponse(set);
  }
  auto report = selector->Select(&source);
  if (!report.ok()) return ErrorResponse(report.status());
  report->times.query_us += setup_us;
  cli::JsonWriter json;
  cli::WriteSelectionReport(json, *report, options);
  return JsonResponse(json.Take());
}

}  // namespace mocapdb::server::internal
