#include "mocapdb/bvh_writer.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "motion/euler.h"

namespace mocapdb {
namespace {

// Deeper levels are written with this indentation: a 20,000-deep chain would
// otherwise spend hundreds of megabytes on tabs.
constexpr size_t kMaxIndent = 32;
// Degrees with 6 decimals: 1.7e-8 rad, far inside the 1e-5 rad round trip.
constexpr int kAngleDecimals = 6;

void AppendFloat(float value, std::string* out) {
  // Shortest fixed text that reads back to the same float: offsets and
  // positions survive the round trip exactly.
  char buf[64];
  auto [end, error] = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::fixed);
  if (error != std::errc()) end = std::to_chars(buf, buf + sizeof buf, value).ptr;
  out->append(buf, end);
}

void AppendAngle(double degrees, std::string* out) {
  char buf[64];
  auto [end, error] =
      std::to_chars(buf, buf + sizeof buf, degrees, std::chars_format::fixed, kAngleDecimals);
  out->append(buf, error == std::errc() ? end : buf);
}

void Indent(size_t depth, std::string* out) { out->append(std::min(depth, kMaxIndent), '\t'); }

// The reader takes a name as the rest of its line, trimmed, with a trailing
// " {" opening the block; a name that cannot come back the same is refused.
bool WritableName(const std::string& name, bool may_be_empty) {
  if (name.empty()) return may_be_empty;
  if (name.find_first_of("\r\n") != std::string::npos) return false;
  auto space = [](char c) { return c == ' ' || c == '\t' || c == '\f' || c == '\v'; };
  if (space(name.front()) || space(name.back())) return false;
  if (name.back() == '{' && (name.size() == 1 || space(name[name.size() - 2]))) return false;
  return true;
}

void AppendOffset(const Vec3& offset, size_t depth, std::string* out) {
  Indent(depth, out);
  out->append("OFFSET ");
  AppendFloat(offset.x, out);
  out->push_back(' ');
  AppendFloat(offset.y, out);
  out->push_back(' ');
  AppendFloat(offset.z, out);
  out->push_back('\n');
}

void AppendEndSite(const EndSite& site, size_t depth, std::string* out) {
  Indent(depth, out);
  out->append("End Site");
  if (!site.name.empty()) out->append(" " + site.name);
  out->push_back('\n');
  Indent(depth, out);
  out->append("{\n");
  AppendOffset(site.offset, depth + 1, out);
  Indent(depth, out);
  out->append("}\n");
}

void OpenJoint(const Joint& joint, size_t depth, std::string* out) {
  Indent(depth, out);
  out->append(joint.parent < 0 ? "ROOT " : "JOINT ");
  out->append(joint.name);
  out->push_back('\n');
  Indent(depth, out);
  out->append("{\n");
  AppendOffset(joint.offset, depth + 1, out);
  Indent(depth + 1, out);
  out->append("CHANNELS " + std::to_string(joint.channels.size()));
  for (Channel channel : joint.channels) {
    out->push_back(' ');
    out->append(ChannelName(channel));
  }
  out->push_back('\n');
}

Status CheckWritable(const Skeleton& skeleton) {
  for (const Joint& joint : skeleton.joints()) {
    if (!WritableName(joint.name, false)) {
      return Status::InvalidArgument("joint name '" + joint.name + "' cannot be written to BVH");
    }
  }
  for (const EndSite& site : skeleton.end_sites()) {
    if (!WritableName(site.name, true)) {
      return Status::InvalidArgument("End Site name '" + site.name + "' cannot be written to BVH");
    }
  }
  return Status::Ok();
}

// The hierarchy with an explicit stack (no recursion, any depth). A joint's
// End Sites are placed among its child joints so that the skeleton's End Site
// order, which is file order, comes back the same on reading.
void AppendHierarchy(const Skeleton& skeleton, std::string* out) {
  const size_t joints = skeleton.joint_count();
  std::vector<std::vector<uint32_t>> children(joints);
  std::vector<std::vector<uint32_t>> sites(joints);
  constexpr size_t kNone = std::numeric_limits<size_t>::max();
  std::vector<size_t> first_site_in_subtree(joints, kNone);
  for (size_t j = 0; j < joints; ++j) {
    int32_t parent = skeleton.joint(j).parent;
    if (parent >= 0) children[parent].push_back(static_cast<uint32_t>(j));
  }
  for (size_t s = 0; s < skeleton.end_sites().size(); ++s) {
    size_t parent = static_cast<size_t>(skeleton.end_sites()[s].parent);
    sites[parent].push_back(static_cast<uint32_t>(s));
    first_site_in_subtree[parent] = std::min(first_site_in_subtree[parent], s);
  }
  for (size_t j = joints; j-- > 0;) {
    int32_t parent = skeleton.joint(j).parent;
    if (parent >= 0) {
      first_site_in_subtree[parent] =
          std::min(first_site_in_subtree[parent], first_site_in_subtree[j]);
    }
  }

  struct Open {
    uint32_t joint;
    size_t next_child = 0;
    size_t next_site = 0;
  };
  std::vector<Open> stack;
  out->append("HIERARCHY\n");
  for (size_t root = 0; root < joints; ++root) {
    if (skeleton.joint(root).parent >= 0) continue;
    OpenJoint(skeleton.joint(root), 0, out);
    stack.push_back(Open{static_cast<uint32_t>(root)});
    while (!stack.empty()) {
      Open& top = stack.back();
      const size_t depth = stack.size();
      const std::vector<uint32_t>& own_sites = sites[top.joint];
      const std::vector<uint32_t>& own_children = children[top.joint];
      // Own End Sites that precede the next child's first End Site go now;
      // a child subtree without End Sites changes no order, so none go before it.
      size_t before = top.next_child < own_children.size()
                          ? first_site_in_subtree[own_children[top.next_child]]
                          : kNone;
      if (before == kNone && top.next_child < own_children.size()) before = 0;
      while (top.next_site < own_sites.size() && own_sites[top.next_site] < before) {
        AppendEndSite(skeleton.end_sites()[own_sites[top.next_site++]], depth, out);
      }
      if (top.next_child < own_children.size()) {
        uint32_t child = own_children[top.next_child++];
        OpenJoint(skeleton.joint(child), depth, out);
        stack.push_back(Open{child});
        continue;
      }
      Indent(depth - 1, out);
      out->append("}\n");
      stack.pop_back();
    }
  }
}

Status AppendFrames(const Motion& motion, FrameRange range, std::string* out) {
  const Skeleton& skeleton = *motion.skeleton;
  std::vector<RotationOrder> orders(skeleton.joint_count());
  for (size_t j = 0; j < skeleton.joint_count(); ++j) {
    orders[j] = RotationOrder::Of(skeleton.joint(j).channels);
  }
  for (uint32_t f = range.begin; f < range.end; ++f) {
    bool first = true;
    for (size_t j = 0; j < skeleton.joint_count(); ++j) {
      const Joint& joint = skeleton.joint(j);
      const Quat& q = motion.rotation(f, static_cast<uint32_t>(j));
      Vec3 t = joint.translation_slot >= 0
                   ? motion.translation(f, static_cast<uint32_t>(joint.translation_slot))
                   : Vec3{};
      if (!std::isfinite(q.w) || !std::isfinite(q.x) || !std::isfinite(q.y) ||
          !std::isfinite(q.z) || !std::isfinite(t.x) || !std::isfinite(t.y) ||
          !std::isfinite(t.z)) {
        return Status::InvalidArgument("frame " + std::to_string(f) + ", joint '" + joint.name +
                                       "': a value is not finite");
      }
      double degrees[3];
      QuatToEuler(q, orders[j], degrees);
      int rotation = 0;
      for (Channel channel : joint.channels) {
        if (!first) out->push_back(' ');
        first = false;
        if (IsRotation(channel)) {
          AppendAngle(degrees[rotation++], out);
        } else {
          int axis = AxisOf(channel);
          AppendFloat(axis == 0 ? t.x : axis == 1 ? t.y : t.z, out);
        }
      }
    }
    out->push_back('\n');
  }
  return Status::Ok();
}

}  // namespace

Status WriteBvh(const Motion& motion, FrameRange range, std::string* out) {
  if (!motion.skeleton) return Status::InvalidArgument("motion has no skeleton");
  const Skeleton& skeleton = *motion.skeleton;
  if (range.begin > range.end || range.end > motion.frame_count) {
    return Status::InvalidArgument("frame range " + std::to_string(range.begin) + ":" +
                                   std::to_string(range.end) + " is outside a motion of " +
                                   std::to_string(motion.frame_count) + " frames");
  }
  if (motion.rotations.size() != size_t{motion.frame_count} * skeleton.joint_count() ||
      motion.translations.size() != size_t{motion.frame_count} * motion.translated_count()) {
    return Status::InvalidArgument("motion arrays do not match its frame count and skeleton");
  }
  if (!std::isfinite(motion.frame_time) || motion.frame_time < 0.0) {
    return Status::InvalidArgument("frame time must be finite and non-negative");
  }
  MOCAPDB_RETURN_IF_ERROR(CheckWritable(skeleton));
  AppendHierarchy(skeleton, out);
  out->append("MOTION\nFrames: " + std::to_string(range.size()) + "\nFrame Time: ");
  char buf[64];
  // Shortest text that reads back to the same double: ".0083333" stays 0.0083333.
  auto [end, error] =
      std::to_chars(buf, buf + sizeof buf, motion.frame_time, std::chars_format::fixed);
  if (error != std::errc()) end = std::to_chars(buf, buf + sizeof buf, motion.frame_time).ptr;
  out->append(buf, end);
  out->push_back('\n');
  return AppendFrames(motion, range, out);
}

Status WriteBvhFile(const Motion& motion, const std::string& path,
                    const OutputFileOptions& options) {
  return WriteBvhFile(motion, FrameRange{0, motion.frame_count}, path, options);
}

Status WriteBvhFile(const Motion& motion, FrameRange range, const std::string& path,
                    const OutputFileOptions& options) {
  std::string text;
  MOCAPDB_RETURN_IF_ERROR(WriteBvh(motion, range, &text));
  return WriteOutputFile(path, text, options);
}

}  // namespace mocapdb
