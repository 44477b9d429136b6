#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "base/number.h"
#include "bvh/bvh_frames_internal.h"
#include "motion/euler.h"

namespace mocapdb::bvh_internal {
namespace {

// Where one joint's values sit in a frame line, worked out once per file.
struct JointPlan {
  RotationOrder order;
  std::array<uint32_t, 3> rotation_value{};           // value index of each rotation channel
  std::array<int64_t, 3> position_value{-1, -1, -1};  // value index per axis, -1 if absent
  int32_t translation_slot = -1;
};

std::vector<JointPlan> MakePlans(const Skeleton& skeleton) {
  std::vector<JointPlan> plans(skeleton.joint_count());
  uint32_t value = 0;
  for (size_t j = 0; j < skeleton.joint_count(); ++j) {
    const Joint& joint = skeleton.joint(j);
    JointPlan& plan = plans[j];
    plan.translation_slot = joint.translation_slot;
    for (Channel channel : joint.channels) {
      if (IsRotation(channel)) {
        plan.rotation_value[plan.order.count] = value;
        plan.order.axes[plan.order.count++] = static_cast<uint8_t>(AxisOf(channel));
      } else {
        plan.position_value[AxisOf(channel)] = value;
      }
      ++value;
    }
  }
  return plans;
}

void ConvertFrame(const std::vector<JointPlan>& plans, const double* values, Quat* rotations,
                  Vec3* translations) {
  for (size_t j = 0; j < plans.size(); ++j) {
    const JointPlan& plan = plans[j];
    double degrees[3];
    for (int r = 0; r < plan.order.count; ++r) degrees[r] = values[plan.rotation_value[r]];
    rotations[j] = EulerToQuat(plan.order, degrees);
    if (plan.translation_slot >= 0) {
      auto axis = [&](int a) {
        return plan.position_value[a] < 0 ? 0.0f
                                          : static_cast<float>(values[plan.position_value[a]]);
      };
      translations[plan.translation_slot] = Vec3{axis(0), axis(1), axis(2)};
    }
  }
}

std::string DeclaredMismatch(uint64_t declared, uint64_t found) {
  return "Frames: declares " + std::to_string(declared) + " frames but the data has " +
         std::to_string(found) + "; using " + std::to_string(found);
}

// A declared count with no data at all is a cut file, not a miscount.
Status NoFrameData(const Lexer& lexer, uint64_t declared, const Token& declared_at) {
  return lexer.Error(declared_at, "Frames: declares " + std::to_string(declared) +
                                      " frames but no frame data follows (truncated?)");
}

// A skeleton without channels has empty frame lines: one line break per frame.
Status ReadEmptyFrames(Lexer& lexer, uint64_t declared, const Token& declared_at, Motion* motion,
                       std::vector<std::string>* warnings) {
  const size_t first_line = lexer.line();
  Token token = lexer.Next();
  if (!token.text.empty()) {
    return lexer.Error(
        token, "a skeleton without channels has empty frame lines, found " + Quoted(token.text));
  }
  const uint64_t lines = lexer.line() - first_line;
  if (lines == 0 && declared > 0) return NoFrameData(lexer, declared, declared_at);
  uint64_t frames = std::min<uint64_t>({declared, lines, std::numeric_limits<uint32_t>::max()});
  if (frames != declared) {
    warnings->push_back(
        lexer.Where(declared_at.line, declared_at.column, DeclaredMismatch(declared, frames)));
  }
  motion->frame_count = static_cast<uint32_t>(frames);
  motion->rotations.assign(frames * motion->joint_count(), Quat::Identity());
  return Status::Ok();
}

}  // namespace

Status ReadFrames(Lexer& lexer, uint64_t declared, const Token& declared_at, Motion* motion,
                  std::vector<std::string>* warnings) {
  const Skeleton& skeleton = *motion->skeleton;
  const size_t channels = skeleton.channel_count();
  if (channels == 0) return ReadEmptyFrames(lexer, declared, declared_at, motion, warnings);
  const size_t joints = skeleton.joint_count();
  const size_t translated = skeleton.translated_joints().size();
  const std::vector<JointPlan> plans = MakePlans(skeleton);

  const char* p = lexer.position();
  const char* const end = lexer.end();
  size_t line = lexer.line();
  const char* line_start = lexer.line_start();
  auto error_at = [&](const char* where, const std::string& message) {
    return lexer.Error(line, static_cast<size_t>(where - line_start) + 1, message);
  };

  // Every value needs at least two bytes (a digit and a separator).
  uint64_t can_hold = static_cast<uint64_t>(end - p) / (2 * channels) + 1;
  uint64_t reserve = std::min(declared, can_hold);
  motion->rotations.reserve(reserve * joints);
  motion->translations.reserve(reserve * translated);

  std::vector<double> values(channels);
  uint64_t frames = 0;
  for (;;) {
    while (p != end && IsInlineSpace(*p)) ++p;
    if (p == end) break;
    if (IsLineBreak(*p)) {
      if (*p == '\r' && p + 1 != end && p[1] == '\n') ++p;
      line_start = ++p;
      ++line;
      continue;
    }
    size_t count = 0;
    for (;;) {
      if (count == channels) {
        return error_at(p, "frame index " + std::to_string(frames) + " has more than " +
                               std::to_string(channels) + " values");
      }
      const char* stop = ParseNumber(p, end, &values[count]);
      if (stop == nullptr || (stop != end && !IsSpace(*stop))) {
        const char* token_end = p;
        while (token_end != end && !IsSpace(*token_end)) ++token_end;
        std::string token = Quoted(std::string_view(p, static_cast<size_t>(token_end - p)));
        return error_at(p, stop == nullptr
                               ? "expected a finite number, found " + token
                               : "malformed number " + token + " (numbers glued together?)");
      }
      if (!std::isfinite(static_cast<float>(values[count]))) {
        const std::string token(p, static_cast<size_t>(stop - p));
        return error_at(p, "value " + Quoted(token) + " " + std::string(kOutOfFloatRange));
      }
      ++count;
      p = stop;
      while (p != end && IsInlineSpace(*p)) ++p;
      if (p == end || IsLineBreak(*p)) break;
    }
    if (count < channels) {
      std::string counts = std::to_string(count) + " of " + std::to_string(channels) + " values";
      return error_at(p, p == end ? "unexpected end of input in frame index " +
                                        std::to_string(frames) + ": " + counts + " (truncated?)"
                                  : "frame index " + std::to_string(frames) + " has " + counts);
    }
    if (frames == std::numeric_limits<uint32_t>::max()) {
      return error_at(p, "more than 4294967295 frames");
    }
    size_t rotation_base = motion->rotations.size();
    size_t translation_base = motion->translations.size();
    motion->rotations.resize(rotation_base + joints);
    motion->translations.resize(translation_base + translated);
    ConvertFrame(plans, values.data(), motion->rotations.data() + rotation_base,
                 motion->translations.data() + translation_base);
    ++frames;
  }
  lexer.Reset(p, line, line_start);
  if (frames == 0 && declared > 0) return NoFrameData(lexer, declared, declared_at);
  if (frames != declared) {
    warnings->push_back(
        lexer.Where(declared_at.line, declared_at.column, DeclaredMismatch(declared, frames)));
  }
  motion->frame_count = static_cast<uint32_t>(frames);
  return Status::Ok();
}

}  // namespace mocapdb::bvh_internal
