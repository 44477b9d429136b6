#include "scene_import/isolated_read.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <limits>

namespace mocapdb::scene_internal {
namespace {

// The child's result on the pipe: little-endian fields in the order below; the child is this
// same program, but the parent still checks every count against the bytes it has.
class Encoder {
 public:
  template <typename T>
  void Put(const T& value) {
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof value);
  }
  void PutString(std::string_view text) {
    Put(static_cast<uint64_t>(text.size()));
    bytes_.append(text);
  }
  template <typename T>
  void PutArray(const std::vector<T>& values) {
    Put(static_cast<uint64_t>(values.size()));
    bytes_.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class Decoder {
 public:
  explicit Decoder(std::string_view bytes) : bytes_(bytes) {}
  template <typename T>
  bool Get(T* value) {
    if (bytes_.size() - at_ < sizeof *value) return false;
    std::memcpy(value, bytes_.data() + at_, sizeof *value);
    at_ += sizeof *value;
    return true;
  }
  bool GetString(std::string* text) {
    uint64_t size;
    if (!Get(&size) || size > bytes_.size() - at_) return false;
    text->assign(bytes_.data() + at_, size);
    at_ += size;
    return true;
  }
  template <typename T>
  bool GetArray(std::vector<T>* values) {
    uint64_t count;
    if (!Get(&count) || count > (bytes_.size() - at_) / sizeof(T)) return false;
    values->resize(count);
    std::memcpy(values->data(), bytes_.data() + at_, count * sizeof(T));
    at_ += count * sizeof(T);
    return true;
  }
  bool AtEnd() const { return at_ == bytes_.size(); }

 private:
  std::string_view bytes_;
  size_t at_ = 0;
};

std::string Encode(const Result<std::vector<SceneMotion>>& result) {
  Encoder out;
  out.Put(static_cast<uint8_t>(result.status().code()));
  if (!result.ok()) {
    out.PutString(result.status().message());
    return out.bytes();
  }
  out.Put(static_cast<uint64_t>(result->size()));
  for (const SceneMotion& scene : *result) {
    out.PutString(scene.name);
    out.PutString(scene.key_suffix);
    out.Put(static_cast<uint64_t>(scene.warnings.size()));
    for (const std::string& warning : scene.warnings) out.PutString(warning);
    const Motion& motion = scene.motion;
    out.Put(motion.frame_time);
    out.Put(motion.frame_count);
    out.Put(static_cast<uint64_t>(motion.joint_count()));
    for (const Joint& joint : motion.skeleton->joints()) {
      out.PutString(joint.name);
      out.Put(joint.parent);
      out.Put(joint.offset);
      out.PutArray(joint.channels);
    }
    out.PutArray(motion.rotations);
    out.PutArray(motion.translations);
  }
  return out.bytes();
}

Status StatusOf(Status::Code code, std::string_view message) {
  switch (code) {
    case Status::Code::kNotFound:
      return Status::NotFound(message);
    case Status::Code::kIOError:
      return Status::IOError(message);
    case Status::Code::kNotSupported:
      return Status::NotSupported(message);
    case Status::Code::kResourceExhausted:
      return Status::ResourceExhausted(message);
    default:
      return Status::InvalidArgument(message);
  }
}

Result<std::vector<SceneMotion>> Decode(std::string_view bytes, const std::string& source_name) {
  const Status truncated =
      Status::InvalidArgument(source_name + ": the reading process returned a damaged result");
  Decoder in(bytes);
  uint8_t code;
  if (!in.Get(&code)) return truncated;
  if (code != static_cast<uint8_t>(Status::Code::kOk)) {
    std::string message;
    if (!in.GetString(&message)) return truncated;
    return StatusOf(static_cast<Status::Code>(code), message);
  }
  uint64_t count;
  if (!in.Get(&count)) return truncated;
  std::vector<SceneMotion> motions;
  for (uint64_t m = 0; m < count; ++m) {
    SceneMotion scene;
    uint64_t warnings, joints;
    if (!in.GetString(&scene.name) || !in.GetString(&scene.key_suffix) || !in.Get(&warnings)) {
      return truncated;
    }
    for (uint64_t w = 0; w < warnings; ++w) {
      if (!in.GetString(&scene.warnings.emplace_back())) return truncated;
    }
    Motion& motion = scene.motion;
    if (!in.Get(&motion.frame_time) || !in.Get(&motion.frame_count) || !in.Get(&joints)) {
      return truncated;
    }
    SkeletonBuilder builder;
    for (uint64_t j = 0; j < joints; ++j) {
      std::string name;
      int32_t parent;
      Vec3 offset;
      std::vector<Channel> channels;
      if (!in.GetString(&name) || !in.Get(&parent) || !in.Get(&offset) || !in.GetArray(&channels) ||
          parent >= static_cast<int64_t>(j)) {
        return truncated;
      }
      builder.AddJoint(std::move(name), parent, offset, std::move(channels));
    }
    auto skeleton = builder.Build();
    if (!skeleton.ok()) return truncated;
    motion.skeleton = std::move(*skeleton);
    if (!in.GetArray(&motion.rotations) || !in.GetArray(&motion.translations) ||
        motion.rotations.size() != uint64_t{motion.frame_count} * motion.joint_count() ||
        motion.translations.size() != uint64_t{motion.frame_count} * motion.translated_count()) {
      return truncated;
    }
    motions.push_back(std::move(scene));
  }
  if (!in.AtEnd()) return truncated;
  return motions;
}

void WriteAll(int fd, const std::string& bytes) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<size_t>(n);
  }
}

}  // namespace

Result<std::vector<SceneMotion>> ReadInChild(const SceneRead& read, const std::string& source_name,
                                             double timeout_seconds) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    return Status::IOError(source_name + ": pipe: " + std::strerror(errno));
  }
  const pid_t child = ::fork();
  if (child < 0) {
    const int error = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    return Status::IOError(source_name + ": fork: " + std::strerror(error));
  }
  if (child == 0) {
    ::close(fds[0]);
    WriteAll(fds[1], Encode(read()));
    ::_exit(0);  // no atexit handlers, no flush of the parent's stdio buffers
  }
  ::close(fds[1]);
  std::string bytes;
  bool timed_out = false;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_seconds);
  char buffer[1 << 16];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now())
                          .count();
    if (left <= 0) {
      timed_out = true;
      break;
    }
    pollfd ready{fds[0], POLLIN, 0};
    const int polled = ::poll(&ready, 1, static_cast<int>(std::min<int64_t>(left, 1 << 30)));
    if (polled < 0 && errno == EINTR) continue;
    if (polled <= 0) continue;
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    bytes.append(buffer, static_cast<size_t>(n));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(child, SIGKILL);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out) {
    return Status::InvalidArgument(source_name + ": reading took more than " +
                                   std::to_string(timeout_seconds) + " s; stopped");
  }
  if (WIFSIGNALED(status)) {
    const int signal = WTERMSIG(status);
    return Status::InvalidArgument(source_name + ": Assimp crashed reading the file (signal " +
                                   std::to_string(signal) + ", " + ::strsignal(signal) + ")");
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    return Status::InvalidArgument(source_name + ": the reading process failed (exit status " +
                                   std::to_string(WEXITSTATUS(status)) + ")");
  }
  return Decode(bytes, source_name);
}

}  // namespace mocapdb::scene_internal
