#include "mocapdb/bvh_reader.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <unordered_map>

#include "base/input_file.h"
#include "base/number.h"
#include "bvh/bvh_frames_internal.h"
#include "bvh/bvh_lexer_internal.h"

namespace mocapdb {
namespace {

using bvh_internal::EqualsIgnoreCase;
using bvh_internal::Lexer;
using bvh_internal::Quoted;
using bvh_internal::Token;

struct RawJoint {
  std::string name;
  int32_t parent = -1;
  Vec3 offset;
  std::vector<Channel> channels;
};

struct RawEndSite {
  int32_t parent = 0;
  Vec3 offset;
  std::string name;
};

// One open `{ ... }` block of the hierarchy. The nesting lives in an explicit
// stack, never in recursion, so a 20,000-deep file cannot exhaust the C++ stack.
struct OpenBlock {
  int32_t joint = -1;     // index into joints, or -1 for an End Site
  int32_t end_site = -1;  // index into end_sites when joint == -1
  Token opened_at;
  bool has_offset = false;
  bool has_channels = false;
};

bool ParseChannelName(std::string_view text, Channel* channel) {
  static constexpr std::string_view kNames[] = {"Xposition", "Yposition", "Zposition",
                                                "Xrotation", "Yrotation", "Zrotation"};
  for (size_t i = 0; i < 6; ++i) {
    if (EqualsIgnoreCase(text, kNames[i])) {
      *channel = static_cast<Channel>(i);
      return true;
    }
  }
  return false;
}

class HierarchyParser {
 public:
  HierarchyParser(Lexer& lexer, const BvhReadOptions& options) : lexer_(lexer), options_(options) {}

  // Parses from HIERARCHY up to and including the MOTION keyword.
  Status Parse();
  Result<std::shared_ptr<const Skeleton>> Build();

 private:
  Status ParseRoot(const Token& root);
  Status OpenJoint(const Token& keyword, int32_t parent);
  Status OpenEndSite(const Token& keyword, int32_t parent);
  Status ExpectOpenBrace(const Token& keyword, bool brace_on_name_line);
  Status ParseOffset(OpenBlock& block, const Token& keyword);
  Status ParseChannels(OpenBlock& block, const Token& keyword);
  Status CheckDepth(const Token& keyword) const;
  std::string BlockName(const OpenBlock& block) const;

  Lexer& lexer_;
  const BvhReadOptions& options_;
  std::vector<RawJoint> joints_;
  std::vector<RawEndSite> end_sites_;
  std::vector<OpenBlock> stack_;
  // Joint name -> the line it was first declared on (names must be unique).
  std::unordered_map<std::string_view, size_t> joint_lines_;
};

Status HierarchyParser::Parse() {
  Token first = lexer_.Next();
  if (first.text.empty()) return lexer_.Error(first, "empty input, expected HIERARCHY");
  if (!EqualsIgnoreCase(first.text, "HIERARCHY")) {
    return lexer_.Error(first, "expected HIERARCHY, found " + Quoted(first.text));
  }
  for (;;) {
    Token token = lexer_.Next();
    if (EqualsIgnoreCase(token.text, "ROOT")) {
      MOCAPDB_RETURN_IF_ERROR(ParseRoot(token));
    } else if (EqualsIgnoreCase(token.text, "MOTION")) {
      if (joints_.empty()) return lexer_.Error(token, "no ROOT before MOTION");
      return Status::Ok();
    } else if (token.text.empty()) {
      return lexer_.Error(token, "unexpected end of input, expected ROOT or MOTION");
    } else {
      return lexer_.Error(token, "expected ROOT or MOTION, found " + Quoted(token.text));
    }
  }
}

Status HierarchyParser::ParseRoot(const Token& root) {
  MOCAPDB_RETURN_IF_ERROR(OpenJoint(root, -1));
  while (!stack_.empty()) {
    Token token = lexer_.Next();
    OpenBlock& block = stack_.back();
    if (EqualsIgnoreCase(token.text, "OFFSET")) {
      MOCAPDB_RETURN_IF_ERROR(ParseOffset(block, token));
    } else if (EqualsIgnoreCase(token.text, "CHANNELS")) {
      MOCAPDB_RETURN_IF_ERROR(ParseChannels(block, token));
    } else if (EqualsIgnoreCase(token.text, "JOINT")) {
      if (block.joint < 0) return lexer_.Error(token, "an End Site cannot have a JOINT");
      MOCAPDB_RETURN_IF_ERROR(OpenJoint(token, block.joint));
    } else if (EqualsIgnoreCase(token.text, "End")) {
      if (block.joint < 0) return lexer_.Error(token, "an End Site cannot have an End Site");
      MOCAPDB_RETURN_IF_ERROR(OpenEndSite(token, block.joint));
    } else if (token.text == "}") {
      if (!block.has_offset) return lexer_.Error(token, BlockName(block) + " has no OFFSET");
      stack_.pop_back();
    } else if (token.text.empty()) {
      return lexer_.Error(token, "unexpected end of input inside " + BlockName(block) +
                                     " (opened at line " + std::to_string(block.opened_at.line) +
                                     ")");
    } else {
      return lexer_.Error(token, "expected OFFSET, CHANNELS, JOINT, End Site or '}' in " +
                                     BlockName(block) + ", found " + Quoted(token.text));
    }
  }
  return Status::Ok();
}

std::string HierarchyParser::BlockName(const OpenBlock& block) const {
  if (block.joint >= 0) return "joint '" + joints_[block.joint].name + "'";
  return "the End Site of joint '" + joints_[end_sites_[block.end_site].parent].name + "'";
}

Status HierarchyParser::CheckDepth(const Token& keyword) const {
  if (stack_.size() >= options_.max_depth) {
    return lexer_.Error(keyword,
                        "hierarchy deeper than " + std::to_string(options_.max_depth) + " levels");
  }
  return Status::Ok();
}

// A name runs to the end of its line (names may hold spaces); a '{' that ends
// the line after a space opens the block, as some writers put it there.
bool StripTrailingBrace(Token* name) {
  std::string_view text = name->text;
  if (text.empty() || text.back() != '{') return false;
  if (text.size() > 1 && !bvh_internal::IsInlineSpace(text[text.size() - 2])) return false;
  text.remove_suffix(1);
  while (!text.empty() && bvh_internal::IsInlineSpace(text.back())) text.remove_suffix(1);
  name->text = text;
  return true;
}

Status HierarchyParser::OpenJoint(const Token& keyword, int32_t parent) {
  MOCAPDB_RETURN_IF_ERROR(CheckDepth(keyword));
  if (joints_.size() >= options_.max_joints) {
    return lexer_.Error(keyword, "more than " + std::to_string(options_.max_joints) + " joints");
  }
  Token name = lexer_.RestOfLine();
  bool brace = StripTrailingBrace(&name);
  if (name.text.empty()) {
    return lexer_.Error(keyword.line, keyword.column + keyword.text.size(),
                        std::string(keyword.text) + " needs a name");
  }
  // A second joint of the same name could not be addressed by name (--joints,
  // JSON object keys): refused, spec/bvh.md section 3.
  const auto [first, inserted] = joint_lines_.emplace(name.text, name.line);
  if (!inserted) {
    return lexer_.Error(name, "duplicate joint name " + Quoted(name.text) +
                                  " (first declared at line " + std::to_string(first->second) +
                                  ")");
  }
  MOCAPDB_RETURN_IF_ERROR(ExpectOpenBrace(keyword, brace));
  joints_.push_back(RawJoint{std::string(name.text), parent, Vec3{}, {}});
  stack_.push_back(OpenBlock{static_cast<int32_t>(joints_.size() - 1), -1, keyword});
  return Status::Ok();
}

Status HierarchyParser::OpenEndSite(const Token& keyword, int32_t parent) {
  MOCAPDB_RETURN_IF_ERROR(CheckDepth(keyword));
  Token site = lexer_.Next();
  if (!EqualsIgnoreCase(site.text, "Site") || site.line != keyword.line) {
    return lexer_.Error(site, "expected 'Site' after 'End'");
  }
  Token name = lexer_.RestOfLine();
  bool brace = StripTrailingBrace(&name);
  MOCAPDB_RETURN_IF_ERROR(ExpectOpenBrace(keyword, brace));
  end_sites_.push_back(RawEndSite{parent, Vec3{}, std::string(name.text)});
  stack_.push_back(OpenBlock{-1, static_cast<int32_t>(end_sites_.size() - 1), keyword});
  return Status::Ok();
}

Status HierarchyParser::ExpectOpenBrace(const Token& keyword, bool brace_on_name_line) {
  if (brace_on_name_line) return Status::Ok();
  Token brace = lexer_.Next();
  if (brace.text == "{") return Status::Ok();
  if (brace.text.empty()) {
    return lexer_.Error(brace,
                        "unexpected end of input, expected '{' after " + std::string(keyword.text));
  }
  return lexer_.Error(brace, "expected '{', found " + Quoted(brace.text));
}

Status HierarchyParser::ParseOffset(OpenBlock& block, const Token& keyword) {
  if (block.has_offset) return lexer_.Error(keyword, BlockName(block) + " has a second OFFSET");
  float xyz[3];
  for (float& value : xyz) {
    Token token = lexer_.Next();
    double parsed = 0.0;
    const char* end = token.text.data() + token.text.size();
    if (token.text.empty() || ParseNumber(token.text.data(), end, &parsed) != end) {
      return lexer_.Error(token,
                          "expected 3 numbers after OFFSET, found " +
                              (token.text.empty() ? "the end of input" : Quoted(token.text)));
    }
    value = static_cast<float>(parsed);
    if (!std::isfinite(value)) {
      return lexer_.Error(token, "OFFSET value " + Quoted(token.text) + " " +
                                     std::string(bvh_internal::kOutOfFloatRange));
    }
  }
  Vec3 offset{xyz[0], xyz[1], xyz[2]};
  if (block.joint >= 0) {
    joints_[block.joint].offset = offset;
  } else {
    end_sites_[block.end_site].offset = offset;
  }
  block.has_offset = true;
  return Status::Ok();
}

Status HierarchyParser::ParseChannels(OpenBlock& block, const Token& keyword) {
  if (block.joint < 0) return lexer_.Error(keyword, "an End Site has no CHANNELS");
  if (block.has_channels) {
    return lexer_.Error(keyword, BlockName(block) + " has a second CHANNELS");
  }
  Token count_token = lexer_.Next();
  uint64_t count = 0;
  const char* end = count_token.text.data() + count_token.text.size();
  if (count_token.text.empty() ||
      ParseUnsignedInteger(count_token.text.data(), end, &count) != end) {
    return lexer_.Error(
        count_token, "expected a channel count after CHANNELS, found " + Quoted(count_token.text));
  }
  if (count > 6) {
    return lexer_.Error(
        count_token, "CHANNELS " + std::string(count_token.text) + ": a joint has 0 to 6 channels");
  }
  std::vector<Channel>& channels = joints_[block.joint].channels;
  uint8_t seen = 0;
  for (uint64_t i = 0; i < count; ++i) {
    Token token = lexer_.Next();
    Channel channel;
    if (!ParseChannelName(token.text, &channel)) {
      return lexer_.Error(
          token, "expected " + std::to_string(count) + " channel names after CHANNELS, found " +
                     (token.text.empty() ? "the end of input" : Quoted(token.text)));
    }
    uint8_t bit = static_cast<uint8_t>(1u << static_cast<unsigned>(channel));
    if (seen & bit) {
      return lexer_.Error(token, "channel " + std::string(ChannelName(channel)) + " repeated");
    }
    seen |= bit;
    channels.push_back(channel);
  }
  block.has_channels = true;
  return Status::Ok();
}

Result<std::shared_ptr<const Skeleton>> HierarchyParser::Build() {
  SkeletonBuilder builder;
  for (RawJoint& joint : joints_) {
    builder.AddJoint(std::move(joint.name), joint.parent, joint.offset, std::move(joint.channels));
  }
  for (RawEndSite& site : end_sites_) {
    builder.AddEndSite(site.parent, site.offset, std::move(site.name));
  }
  return builder.Build();
}

// After MOTION: "Frames: N" and "Frame Time: T", then the frame lines.
Status ParseMotion(Lexer& lexer, BvhDocument* document) {
  Token frames = lexer.Next();
  if (EqualsIgnoreCase(frames.text, "Frames")) {
    Token colon = lexer.Next();
    if (colon.text != ":") return lexer.Error(colon, "expected ':' after Frames");
  } else if (!EqualsIgnoreCase(frames.text, "Frames:")) {
    return lexer.Error(frames, "expected 'Frames:', found " + Quoted(frames.text));
  }
  Token count_token = lexer.Next();
  uint64_t declared = 0;
  const char* end = count_token.text.data() + count_token.text.size();
  if (count_token.text.empty() ||
      ParseUnsignedInteger(count_token.text.data(), end, &declared) != end) {
    return lexer.Error(count_token,
                       "expected a frame count after Frames:, found " + Quoted(count_token.text));
  }
  Token frame = lexer.Next();
  Token time = lexer.Next();
  bool time_glued = EqualsIgnoreCase(time.text, "Time");
  if (!EqualsIgnoreCase(frame.text, "Frame") ||
      !(EqualsIgnoreCase(time.text, "Time:") || time_glued)) {
    return lexer.Error(frame, "expected 'Frame Time:', found " + Quoted(frame.text));
  }
  if (time_glued) {
    Token colon = lexer.Next();
    if (colon.text != ":") return lexer.Error(colon, "expected ':' after Frame Time");
  }
  Token value = lexer.Next();
  double frame_time = 0.0;
  end = value.text.data() + value.text.size();
  if (value.text.empty() || ParseNumber(value.text.data(), end, &frame_time) != end ||
      frame_time < 0.0) {
    return lexer.Error(value, "expected a non-negative frame time, found " + Quoted(value.text));
  }
  document->motion.frame_time = frame_time;
  Token rest = lexer.RestOfLine();
  if (!rest.text.empty()) {
    return lexer.Error(rest, "unexpected " + Quoted(rest.text) + " after the frame time");
  }
  return bvh_internal::ReadFrames(lexer, declared, count_token, &document->motion,
                                  &document->warnings);
}

}  // namespace

Result<BvhDocument> ReadBvh(std::string_view text, const BvhReadOptions& options) {
  Lexer lexer(text, options.source_name);
  HierarchyParser hierarchy(lexer, options);
  MOCAPDB_RETURN_IF_ERROR(hierarchy.Parse());
  auto skeleton = hierarchy.Build();
  if (!skeleton.ok()) return skeleton.status().WithContext(options.source_name);
  BvhDocument document;
  document.motion.skeleton = std::move(skeleton).value();
  MOCAPDB_RETURN_IF_ERROR(ParseMotion(lexer, &document));
  return document;
}

Result<BvhDocument> ReadBvhFile(const std::string& path, BvhReadOptions options) {
  if (options.source_name == BvhReadOptions().source_name) options.source_name = path;
  MOCAPDB_ASSIGN_OR_RETURN(const std::string text, ReadInputFile(path, options.max_file_bytes));
  return ReadBvh(text, options);
}

}  // namespace mocapdb
