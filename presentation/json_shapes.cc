#include "presentation/json_shapes.h"

#include <cmath>
#include <utility>
#include <vector>

#include "mocapdb/database.h"

namespace mocapdb::cli {
namespace {

void WriteOptionalFrame(JsonWriter& json, const std::optional<uint32_t>& frame) {
  if (frame) {
    json.Uint(*frame);
  } else {
    json.Null();
  }
}

void WriteChoiceFields(JsonWriter& json, const Choice& choice) {
  WriteChoicePlace(json, choice);
  json.BoolField("under_threshold", choice.under_threshold);
  json.UintField("iteration", choice.iteration);
}

}  // namespace

uint64_t PhaseCount(const PhaseIndex& index, uint32_t label, std::optional<uint32_t> motion) {
  if (!motion) return index.LabelPhaseCount(label);
  const uint32_t group = index.LowerBoundGroup(label, *motion);
  if (group == index.GroupCount(label) || index.GroupMotion(label, group) != *motion) return 0;
  return index.GroupIntervals(label, group).count;
}

void WriteChoicePlace(JsonWriter& json, const Choice& choice) {
  json.StringField("key", choice.key);
  json.UintField("start_frame", choice.start_frame);
  json.UintField("end_frame", choice.end_frame);
  json.DoubleField("distance", choice.distance);
}

void WriteFrameSpan(JsonWriter& json, const FrameRange& frames) {
  json.BeginArray();
  json.Uint(frames.begin);
  json.Uint(frames.end);
  json.EndArray();
}

void WritePathError(JsonWriter& json, const PathError& error) {
  json.BeginObject();
  json.DoubleField("mean", error.mean);
  json.DoubleField("max", error.max);
  json.DoubleField("end", error.end);
  json.EndObject();
}

void WriteVec3(JsonWriter& json, const Vec3& v) {
  json.BeginArray();
  json.Float(v.x);
  json.Float(v.y);
  json.Float(v.z);
  json.EndArray();
}

void WriteQuat(JsonWriter& json, const Quat& q) {
  json.BeginArray();
  json.Float(q.w);
  json.Float(q.x);
  json.Float(q.y);
  json.Float(q.z);
  json.EndArray();
}

void WriteQueryHit(JsonWriter& json, const QueryHit& hit) {
  json.BeginObject();
  json.StringField("key", hit.key);
  json.DoubleField("start_ms", hit.start_ms);
  json.DoubleField("end_ms", hit.end_ms);
  json.Key("start_frame");
  WriteOptionalFrame(json, hit.start_frame);
  json.Key("end_frame");
  WriteOptionalFrame(json, hit.end_frame);
  json.BoolField("damaged", hit.raw_data_damaged);
  json.Key("phases");
  json.BeginArray();
  for (const MatchedPhase& phase : hit.phases) {
    json.BeginObject();
    json.StringField("channel", phase.channel);
    json.StringField("value", phase.value);
    json.DoubleField("start_ms", phase.start_ms);
    json.DoubleField("end_ms", phase.end_ms);
    json.EndObject();
  }
  json.EndArray();
  json.EndObject();
}

void WriteSelectionReport(JsonWriter& json, const SelectionReport& report,
                          const SelectOptions& options) {
  json.BeginObject();
  if (report.choices.empty()) {
    json.Key("key");
    json.Null();
  } else {
    WriteChoiceFields(json, report.choices.front());
  }
  json.UintField("iterations", report.iterations);
  json.UintField("abandoned", report.abandoned);
  json.UintField("skipped", report.skipped);
  json.Key("skipped_because");
  json.BeginObject();
  json.UintField("no_motion", report.skipped_no_motion);
  json.UintField("other_skeleton", report.skipped_other_skeleton);
  json.UintField("no_frames", report.skipped_no_frames);
  json.EndObject();
  json.BoolField("budget_exhausted", report.budget_exhausted);
  json.StringField("mode", options.mode == SelectMode::kFirst  ? "first"
                           : options.mode == SelectMode::kBest ? "best"
                                                               : "k-best");
  json.UintField("window", options.window);
  json.Key("time_us");
  json.BeginObject();
  json.MicrosecondsField("query", report.times.query_us);
  json.MicrosecondsField("dtw", report.times.dtw_us);
  json.MicrosecondsField("get", report.times.get_us);
  json.EndObject();
  if (options.mode == SelectMode::kKBest) {
    json.Key("choices");
    json.BeginArray();
    for (const Choice& choice : report.choices) {
      json.BeginObject();
      WriteChoiceFields(json, choice);
      json.EndObject();
    }
    json.EndArray();
  }
  json.EndObject();
}

void WritePhaseDictionary(JsonWriter& json, const PhaseIndex& index,
                          std::optional<uint32_t> motion) {
  json.BeginObject();
  json.Key("channels");
  json.BeginArray();
  for (uint32_t channel = 0; channel < index.channel_count(); ++channel) {
    const PhaseIndex::LabelRange labels = index.ChannelLabels(channel);
    std::vector<std::pair<std::string_view, uint64_t>> values;
    for (uint32_t label = labels.first; label < labels.first + labels.count; ++label) {
      const uint64_t count = PhaseCount(index, label, motion);
      if (count > 0) values.emplace_back(index.LabelValue(label), count);
    }
    if (values.empty()) continue;
    json.BeginObject();
    json.StringField("name", index.ChannelName(channel));
    json.StringField("query_name", QueryName(index.ChannelName(channel)));
    json.Key("values");
    json.BeginObject();
    for (const auto& [value, count] : values) {
      json.Key(value);
      json.Uint(count);
    }
    json.EndObject();
    json.Key("query_values");
    json.BeginArray();
    for (const auto& value : values) json.String(QueryName(value.first));
    json.EndArray();
    json.EndObject();
  }
  json.EndArray();
  json.EndObject();
}

void WriteJoints(JsonWriter& json, const Skeleton& skeleton) {
  json.BeginArray();
  for (const Joint& joint : skeleton.joints()) {
    json.BeginObject();
    json.StringField("name", joint.name);
    json.IntField("parent", joint.parent);
    json.Key("offset");
    WriteVec3(json, joint.offset);
    json.Key("channels");
    json.BeginArray();
    for (Channel channel : joint.channels) json.String(ChannelName(channel));
    json.EndArray();
    json.EndObject();
  }
  json.EndArray();
}

void WriteMotionHeader(JsonWriter& json, const MotionRef& motion) {
  json.StringField("key", motion.key());
  json.UintField("frame_count", motion.frame_count());
  json.UintField("joint_count", motion.joint_count());
  json.DoubleField("frame_time", motion.frame_time());
}

void WriteMotionSummary(JsonWriter& json, const MotionRef& motion,
                        const std::optional<LossyErrorInfo>& lossy) {
  json.BeginObject();
  WriteMotionHeader(json, motion);
  json.StringField("layout", LayoutName(motion.layout()));
  WriteLossyField(json, lossy);
  json.EndObject();
}

void WriteLossyField(JsonWriter& json, const std::optional<LossyErrorInfo>& lossy) {
  json.Key("lossy");
  if (!lossy) {
    json.Null();
    return;
  }
  json.BeginObject();
  json.DoubleField("bound", lossy->bound);
  json.DoubleField("shell", lossy->shell);
  json.DoubleField("max_error", lossy->max_error);
  json.DoubleField("p99_error", lossy->p99_error);
  json.Key("metres_per_unit");
  std::isnan(lossy->metres_per_unit) ? json.Null() : json.Double(lossy->metres_per_unit);
  json.BoolField("inherited", lossy->inherited);
  json.EndObject();
}

void WriteRejectedNewerState(JsonWriter& json, const Database& db) {
  WriteRejectedNewerState(json, db.RejectedNewerState());
}

void WriteRejectedNewerState(JsonWriter& json, const std::vector<std::string>& lines) {
  json.Key("rejected_newer_state");
  json.BeginArray();
  for (const std::string& line : lines) json.String(line);
  json.EndArray();
}

void WriteMatchFields(JsonWriter& json, const PoseMatch& match) {
  json.StringField("key", match.key);
  json.UintField("frame", match.frame);
  json.FloatField("cost", match.cost);
  json.Key("segment");
  if (match.segment < 0) {
    json.Null();
    return;
  }
  json.BeginObject();
  json.IntField("index", match.segment);
  json.UintField("start_frame", match.segment_frames.begin);
  json.UintField("end_frame", match.segment_frames.end);
  json.EndObject();
}

void WriteMatchTotals(JsonWriter& json, const PoseSearchResult& result, double search_us,
                      std::optional<double> rerank_us, std::span<const LeftOutMotion> left_out) {
  json.Key("time_us");
  json.BeginObject();
  json.MicrosecondsField("search", search_us);
  if (rerank_us) {
    json.MicrosecondsField("rerank", *rerank_us);
  }
  json.EndObject();
  json.UintField("candidate_frames", result.candidate_frames);
  json.UintField("evaluated_frames", result.evaluated_frames);
  json.BoolField("budget_exhausted", result.budget_exhausted);
  json.Key("left_out");
  WriteLeftOut(json, left_out);
}

Status WriteCostParts(JsonWriter& json, const PoseIndex& index, std::span<const float> query,
                      const PoseMatch& match, const PoseSearchOptions& options) {
  MOCAPDB_ASSIGN_OR_RETURN(CostBreakdown parts, ExplainCost(index, query, match, options));
  json.Key("cost_parts");
  json.BeginObject();
  json.Key("features");
  json.BeginArray();
  for (const FeatureCost& feature : parts.features) {
    json.BeginObject();
    json.StringField("feature", feature.feature);
    json.DoubleField("cost", feature.cost);
    json.EndObject();
  }
  json.EndArray();
  json.Key("groups");
  json.BeginArray();
  for (const GroupCost& group : parts.groups) {
    json.BeginObject();
    json.StringField("group", group.group);
    json.DoubleField("cost", group.cost);
    json.EndObject();
  }
  json.EndArray();
  json.DoubleField("continuation_bias", parts.continuation_bias);
  json.DoubleField("total", parts.total);
  json.EndObject();
  return Status::Ok();
}

void WriteLeftOut(JsonWriter& json, std::span<const LeftOutMotion> left_out) {
  json.BeginArray();
  for (const LeftOutMotion& motion : left_out) {
    json.BeginObject();
    json.StringField("key", motion.key);
    json.StringField("reason", motion.reason);
    json.EndObject();
  }
  json.EndArray();
}

}  // namespace mocapdb::cli
