#include "format/skeleton_codec.h"

#include <cstdint>
#include <cstring>

namespace mocapdb::internal {
namespace {

class BlobWriter {
 public:
  template <typename T>
  void Put(T value) {
    size_t at = bytes_.size();
    bytes_.resize(at + sizeof(T));
    std::memcpy(bytes_.data() + at, &value, sizeof(T));
  }
  void PutString(const std::string& text) {
    Put<uint32_t>(static_cast<uint32_t>(text.size()));
    size_t at = bytes_.size();
    bytes_.resize(at + text.size());
    std::memcpy(bytes_.data() + at, text.data(), text.size());
  }
  void PutVec3(const Vec3& v) {
    Put(v.x);
    Put(v.y);
    Put(v.z);
  }
  std::vector<std::byte> Take() { return std::move(bytes_); }

 private:
  std::vector<std::byte> bytes_;
};

class BlobReader {
 public:
  BlobReader(std::span<const std::byte> blob, const std::string& where)
      : blob_(blob), where_(where) {}

  template <typename T>
  Status Get(T* value) {
    if (blob_.size() - at_ < sizeof(T)) return Truncated();
    std::memcpy(value, blob_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return Status::Ok();
  }
  Status GetString(std::string* text) {
    uint32_t length = 0;
    MOCAPDB_RETURN_IF_ERROR(Get(&length));
    if (blob_.size() - at_ < length) return Truncated();
    text->assign(reinterpret_cast<const char*>(blob_.data() + at_), length);
    at_ += length;
    return Status::Ok();
  }
  Status GetVec3(Vec3* v) {
    MOCAPDB_RETURN_IF_ERROR(Get(&v->x));
    MOCAPDB_RETURN_IF_ERROR(Get(&v->y));
    return Get(&v->z);
  }
  size_t remaining() const { return blob_.size() - at_; }
  Status Fail(const std::string& what) const {
    return Status::Corruption(where_ + ": byte " + std::to_string(at_) +
                              " of the skeleton: " + what);
  }

 private:
  Status Truncated() const { return Fail("the blob ends inside a field"); }
  std::span<const std::byte> blob_;
  const std::string& where_;
  size_t at_ = 0;
};

// The fewest bytes a joint and an end site take in a blob: bounds the counts.
constexpr size_t kMinJointBytes = 4 + 4 + 12 + 1;
constexpr size_t kMinEndSiteBytes = 4 + 12 + 4;

}  // namespace

std::vector<std::byte> EncodeSkeleton(const Skeleton& skeleton) {
  BlobWriter out;
  out.Put<uint32_t>(static_cast<uint32_t>(skeleton.joint_count()));
  out.Put<uint32_t>(static_cast<uint32_t>(skeleton.end_sites().size()));
  for (const Joint& joint : skeleton.joints()) {
    out.PutString(joint.name);
    out.Put<int32_t>(joint.parent);
    out.PutVec3(joint.offset);
    out.Put<uint8_t>(static_cast<uint8_t>(joint.channels.size()));
    for (Channel channel : joint.channels) out.Put<uint8_t>(static_cast<uint8_t>(channel));
  }
  for (const EndSite& site : skeleton.end_sites()) {
    out.Put<int32_t>(site.parent);
    out.PutVec3(site.offset);
    out.PutString(site.name);
  }
  return out.Take();
}

Result<std::shared_ptr<const Skeleton>> DecodeSkeleton(std::span<const std::byte> blob,
                                                       const std::string& where) {
  BlobReader in(blob, where);
  uint32_t joint_count = 0;
  uint32_t end_site_count = 0;
  MOCAPDB_RETURN_IF_ERROR(in.Get(&joint_count));
  MOCAPDB_RETURN_IF_ERROR(in.Get(&end_site_count));
  if (uint64_t{joint_count} * kMinJointBytes + uint64_t{end_site_count} * kMinEndSiteBytes >
      in.remaining()) {
    return in.Fail("counts of " + std::to_string(joint_count) + " joints and " +
                   std::to_string(end_site_count) + " end sites do not fit in the blob");
  }
  SkeletonBuilder builder;
  for (uint32_t i = 0; i < joint_count; ++i) {
    std::string name;
    int32_t parent = 0;
    Vec3 offset;
    uint8_t channel_count = 0;
    MOCAPDB_RETURN_IF_ERROR(in.GetString(&name));
    MOCAPDB_RETURN_IF_ERROR(in.Get(&parent));
    MOCAPDB_RETURN_IF_ERROR(in.GetVec3(&offset));
    MOCAPDB_RETURN_IF_ERROR(in.Get(&channel_count));
    if (channel_count > 6)
      return in.Fail("a joint with " + std::to_string(channel_count) + " channels");
    std::vector<Channel> channels(channel_count);
    for (Channel& channel : channels) {
      uint8_t code = 0;
      MOCAPDB_RETURN_IF_ERROR(in.Get(&code));
      if (code > 5) return in.Fail("unknown channel code " + std::to_string(code));
      channel = static_cast<Channel>(code);
    }
    if (parent < -1 || parent >= static_cast<int32_t>(i)) {
      return in.Fail("joint " + std::to_string(i) + " has parent " + std::to_string(parent));
    }
    builder.AddJoint(std::move(name), parent, offset, std::move(channels));
  }
  for (uint32_t i = 0; i < end_site_count; ++i) {
    int32_t parent = 0;
    Vec3 offset;
    std::string name;
    MOCAPDB_RETURN_IF_ERROR(in.Get(&parent));
    MOCAPDB_RETURN_IF_ERROR(in.GetVec3(&offset));
    MOCAPDB_RETURN_IF_ERROR(in.GetString(&name));
    builder.AddEndSite(parent, offset, std::move(name));
  }
  if (in.remaining() != 0) return in.Fail(std::to_string(in.remaining()) + " bytes left over");
  auto built = builder.Build();
  if (!built.ok()) return in.Fail(std::string(built.status().message()));
  return std::move(built).value();
}

}  // namespace mocapdb::internal
