// Fuzzes the lossy fragment decoder (spec/format.md 5.3.4; section 11: the
// bytes may be hostile). The first three input bytes choose the fragment's
// shape (columns 1 to 16, of which the first ones rotations, 1 to 96 valid
// frames); the rest are its stored bytes. They are decoded unverified (so the
// checksums do not hide the parser) as a whole and as a few frames of every
// second column: nothing may crash, read outside the input or write outside
// the chunks, and both decodes must agree.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "lossy/fragment_codec.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using mocapdb::lossy::LossyFragmentReader;
  using mocapdb::lossy::LossyFragmentShape;
  if (size < 3) return 0;
  LossyFragmentShape shape;
  shape.columns = 1 + data[0] % 16;
  shape.rotations = data[1] % (shape.columns + 1);
  shape.valid_frames = 1 + data[2] % 96;
  const auto* bytes = reinterpret_cast<const std::byte*>(data + 3);
  // A copy of exactly the stored bytes, so that a read past them is caught by ASan.
  std::vector<std::byte> stored(bytes, bytes + (size - 3));
  auto name = [] { return std::string("fuzz: "); };
  auto reader = LossyFragmentReader::Open(stored, shape, 7, 0, false, name);
  if (!reader.ok()) return 0;
  std::vector<std::vector<std::byte>> whole(shape.columns), part(shape.columns);
  std::vector<std::byte*> all(shape.columns), some(shape.columns, nullptr);
  for (uint32_t c = 0; c < shape.columns; ++c) {
    const size_t element = c < shape.rotations ? 16 : 12;
    whole[c].assign(element * shape.valid_frames, std::byte{0});
    part[c].assign(element * shape.valid_frames, std::byte{0});
    all[c] = whole[c].data();
    if (c % 2 == 0) some[c] = part[c].data();
  }
  const bool whole_ok = reader->Decode(0, shape.valid_frames, all, false, name).ok();
  const uint32_t begin = shape.valid_frames / 3;
  const uint32_t end = begin + (shape.valid_frames - begin + 1) / 2;
  const bool part_ok = reader->Decode(begin, end, some, false, name).ok();
  if (whole_ok && part_ok) {
    for (uint32_t c = 0; c < shape.columns; c += 2) {
      const size_t element = c < shape.rotations ? 16 : 12;
      if (std::memcmp(whole[c].data() + begin * element, part[c].data() + begin * element,
                      (end - begin) * element) != 0) {
        __builtin_trap();
      }
    }
  }
  return 0;
}
