#include "tools/json_shapes.h"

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
  json.Key("key");
  json.String(choice.key);
  json.Key("start_frame");
  json.Uint(choice.start_frame);
  json.Key("end_frame");
  json.Uint(choice.end_frame);
  json.Key("distance");
  json.Double(choice.distance);
  json.Key("under_threshold");
  json.Bool(choice.under_threshold);
  json.Key("iteration");
  json.Uint(choice.iteration);
}

}  // namespace

uint64_t PhaseCount(const PhaseIndex& index, uint32_t label, std::optional<uint32_t> motion) {
  if (!motion) return index.LabelPhaseCount(label);
  const uint32_t group = index.LowerBoundGroup(label, *motion);
  if (group == index.GroupCount(label) || index.GroupMotion(label, group) != *motion) return 0;
  return index.GroupIntervals(label, group).count;
}

void WriteVec3(JsonWriter& json, const Vec3& v) {
  json.BeginArray();
  json.Float(v.x);
  json.Float(v.y);
  json.Float(v.z);
  json.EndArray();
}

void WriteQueryHit(JsonWriter& json, const QueryHit& hit) {
  json.BeginObject();
  json.Key("key");
  json.String(hit.key);
  json.Key("start_ms");
  json.Double(hit.start_ms);
  json.Key("end_ms");
  json.Double(hit.end_ms);
  json.Key("start_frame");
  WriteOptionalFrame(json, hit.start_frame);
  json.Key("end_frame");
  WriteOptionalFrame(json, hit.end_frame);
  json.Key("damaged");
  json.Bool(hit.raw_data_damaged);
  json.Key("phases");
  json.BeginArray();
  for (const MatchedPhase& phase : hit.phases) {
    json.BeginObject();
    json.Key("channel");
    json.String(phase.channel);
    json.Key("value");
    json.String(phase.value);
    json.Key("start_ms");
    json.Double(phase.start_ms);
    json.Key("end_ms");
    json.Double(phase.end_ms);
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
  json.Key("iterations");
  json.Uint(report.iterations);
  json.Key("abandoned");
  json.Uint(report.abandoned);
  json.Key("skipped");
  json.Uint(report.skipped);
  json.Key("budget_exhausted");
  json.Bool(report.budget_exhausted);
  json.Key("mode");
  json.String(options.mode == SelectMode::kFirst  ? "first"
              : options.mode == SelectMode::kBest ? "best"
                                                  : "k-best");
  json.Key("window");
  json.Uint(options.window);
  json.Key("time_us");
  json.BeginObject();
  json.Key("query");
  json.Double(report.times.query_us);
  json.Key("dtw");
  json.Double(report.times.dtw_us);
  json.Key("get");
  json.Double(report.times.get_us);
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
    json.Key("name");
    json.String(index.ChannelName(channel));
    json.Key("query_name");
    json.String(QueryName(index.ChannelName(channel)));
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
    json.Key("name");
    json.String(joint.name);
    json.Key("parent");
    json.Int(joint.parent);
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

void WriteMotionSummary(JsonWriter& json, const MotionRef& motion) {
  json.BeginObject();
  json.Key("key");
  json.String(motion.key());
  json.Key("frame_count");
  json.Uint(motion.frame_count());
  json.Key("joint_count");
  json.Uint(motion.joint_count());
  json.Key("frame_time");
  json.Double(motion.frame_time());
  json.Key("layout");
  json.String(LayoutName(motion.layout()));
  json.EndObject();
}

void WriteMatchFields(JsonWriter& json, const PoseMatch& match) {
  json.Key("key");
  json.String(match.key);
  json.Key("frame");
  json.Uint(match.frame);
  json.Key("cost");
  json.Float(match.cost);
  json.Key("segment");
  if (match.segment < 0) {
    json.Null();
    return;
  }
  json.BeginObject();
  json.Key("index");
  json.Int(match.segment);
  json.Key("start_frame");
  json.Uint(match.segment_frames.begin);
  json.Key("end_frame");
  json.Uint(match.segment_frames.end);
  json.EndObject();
}

void WriteMatchTotals(JsonWriter& json, const PoseSearchResult& result, double search_us,
                      std::optional<double> rerank_us, std::span<const LeftOutMotion> left_out) {
  json.Key("time_us");
  json.BeginObject();
  json.Key("search");
  json.Double(search_us);
  if (rerank_us) {
    json.Key("rerank");
    json.Double(*rerank_us);
  }
  json.EndObject();
  json.Key("candidate_frames");
  json.Uint(result.candidate_frames);
  json.Key("evaluated_frames");
  json.Uint(result.evaluated_frames);
  json.Key("budget_exhausted");
  json.Bool(result.budget_exhausted);
  json.Key("left_out");
  json.BeginArray();
  for (const LeftOutMotion& motion : left_out) {
    json.BeginObject();
    json.Key("key");
    json.String(motion.key);
    json.Key("reason");
    json.String(motion.reason);
    json.EndObject();
  }
  json.EndArray();
}

}  // namespace mocapdb::cli
