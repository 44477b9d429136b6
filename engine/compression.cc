#include "engine/compression.h"

#include <zstd.h>

#include <cstdint>
#include <cstring>
#include <memory>

namespace mocapdb::internal {
namespace {

struct DctxDeleter {
  void operator()(ZSTD_DCtx* context) const { ZSTD_freeDCtx(context); }
};
struct CctxDeleter {
  void operator()(ZSTD_CCtx* context) const { ZSTD_freeCCtx(context); }
};

// Calls fn(chunk_offset_in_raw, element_bytes) for every chunk of the shape,
// in fragment order.
template <typename Fn>
void ForEachChunk(const FragmentShape& shape, Fn fn) {
  uint64_t at = 0;
  for (uint32_t i = 0; i < shape.quat_chunks; ++i, at += QuatChunkBytes(shape.frames)) fn(at, 16u);
  for (uint32_t i = 0; i < shape.vec_chunks; ++i, at += VecChunkBytes(shape.frames)) fn(at, 12u);
}

void ShuffleChunk(const std::byte* chunk, uint32_t frames, uint32_t element_bytes,
                  std::byte* planes) {
  uint32_t lanes = element_bytes / 4;
  for (uint32_t lane = 0; lane < lanes; ++lane) {
    uint32_t previous = 0;
    for (uint32_t i = 0; i < frames; ++i) {
      uint32_t value;
      std::memcpy(&value, chunk + size_t{i} * element_bytes + lane * 4, 4);
      uint32_t coded = value ^ previous;
      previous = value;
      for (uint32_t k = 0; k < 4; ++k) {
        planes[size_t{lane * 4 + k} * frames + i] = static_cast<std::byte>(coded >> (8 * k));
      }
    }
  }
}

void UnshuffleChunk(const std::byte* planes, uint32_t frames, uint32_t element_bytes,
                    std::byte* chunk) {
  uint32_t lanes = element_bytes / 4;
  for (uint32_t lane = 0; lane < lanes; ++lane) {
    const auto* p0 = reinterpret_cast<const uint8_t*>(planes + size_t{lane * 4} * frames);
    const uint8_t* p1 = p0 + frames;
    const uint8_t* p2 = p1 + frames;
    const uint8_t* p3 = p2 + frames;
    uint32_t value = 0;
    for (uint32_t i = 0; i < frames; ++i) {
      uint32_t coded =
          uint32_t{p0[i]} | uint32_t{p1[i]} << 8 | uint32_t{p2[i]} << 16 | uint32_t{p3[i]} << 24;
      value ^= coded;
      std::memcpy(chunk + size_t{i} * element_bytes + lane * 4, &value, 4);
    }
  }
}

}  // namespace

Status CompressFragment(std::span<const std::byte> raw, const FragmentShape& shape, int level,
                        std::vector<std::byte>* out) {
  thread_local std::vector<std::byte> stream;
  thread_local std::unique_ptr<ZSTD_CCtx, CctxDeleter> context(ZSTD_createCCtx());
  if (raw.size() != shape.raw_size()) {
    return Status::InvalidArgument("compress: fragment size does not match its shape");
  }
  stream.resize(shape.stream_size());
  uint64_t stream_at = 0;
  ForEachChunk(shape, [&](uint64_t chunk_at, uint32_t element_bytes) {
    ShuffleChunk(raw.data() + chunk_at, shape.frames, element_bytes, stream.data() + stream_at);
    stream_at += uint64_t{shape.frames} * element_bytes;
  });
  size_t bound = ZSTD_compressBound(stream.size());
  size_t at = out->size();
  out->resize(at + bound);
  size_t written = ZSTD_compressCCtx(context.get(), out->data() + at, bound, stream.data(),
                                     stream.size(), level);
  if (ZSTD_isError(written)) {
    out->resize(at);
    return Status::IOError(std::string("zstd compression failed: ") + ZSTD_getErrorName(written));
  }
  out->resize(at + written);
  return Status::Ok();
}

Status DecompressFragment(std::span<const std::byte> stored, const FragmentShape& shape,
                          std::span<std::byte> raw, const std::string& where) {
  thread_local std::vector<std::byte> stream;
  thread_local std::unique_ptr<ZSTD_DCtx, DctxDeleter> context(ZSTD_createDCtx());
  uint64_t expected = shape.stream_size();
  if (raw.size() != shape.raw_size()) {
    return Status::Corruption(where + ": fragment size does not match the layout");
  }
  unsigned long long declared = ZSTD_getFrameContentSize(stored.data(), stored.size());
  if (declared != expected) {
    return Status::Corruption(where + ": the zstd frame does not declare the expected " +
                              std::to_string(expected) + " bytes");
  }
  stream.resize(expected);
  size_t got = ZSTD_decompressDCtx(context.get(), stream.data(), stream.size(), stored.data(),
                                   stored.size());
  if (ZSTD_isError(got) || got != expected) {
    return Status::Corruption(
        where +
        ": zstd: " + (ZSTD_isError(got) ? std::string(ZSTD_getErrorName(got)) : "short output"));
  }
  uint64_t stream_at = 0;
  ForEachChunk(shape, [&](uint64_t chunk_at, uint32_t element_bytes) {
    UnshuffleChunk(stream.data() + stream_at, shape.frames, element_bytes, raw.data() + chunk_at);
    stream_at += uint64_t{shape.frames} * element_bytes;
  });
  // Keep a huge fragment's scratch from pinning memory after the call.
  if (stream.capacity() > (uint64_t{64} << 20)) std::vector<std::byte>().swap(stream);
  return Status::Ok();
}

}  // namespace mocapdb::internal
