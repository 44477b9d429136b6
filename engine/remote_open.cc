#include "engine/remote_open.h"

#include <cstring>
#include <utility>

#include "engine/mapped_file.h"
#include "engine/superblock.h"

namespace mocapdb::internal {

Result<std::unique_ptr<Snapshot>> LoadRemoteSnapshot(std::shared_ptr<RemoteFile> remote,
                                                     const Snapshot* previous) {
  const uint64_t length = remote->length();
  RemoteFile* file = remote.get();
  // The head is present after the open: reading it makes no request.
  SuperblockSource source{
      remote->url(),
      [file, length](uint64_t offset, void* buffer, size_t size) -> Result<size_t> {
        if (offset >= length) return size_t{0};
        const size_t n = static_cast<size_t>(std::min<uint64_t>(size, length - offset));
        std::memcpy(buffer, file->data() + offset, n);
        return n;
      },
      [length]() -> Result<uint64_t> { return length; }};
  SuperblockChoice choice = ChooseSuperblock(source, length);
  if (!choice.chosen) return choice.error.WithContext(remote->url());
  const file_format::Superblock& sb = *choice.chosen;
  // Inside the opening tail unless the last commit's metadata is larger than it.
  const RemoteFile::Range tables[] = {{sb.skeletons.offset, sb.skeletons.length},
                                      {sb.sections.offset, sb.sections.length}};
  MOCAPDB_RETURN_IF_ERROR(remote->Fetch(tables));
  const std::string url = remote->url();
  return Snapshot::Create(url, MappedFile::OverRemote(std::move(remote)), sb,
                          std::move(choice.rejections), choice.newer_state_rejected, previous);
}

}  // namespace mocapdb::internal
