/**
 * @file
 * The checkpoint file (OUTPUT_DIR/checkpoint.bin): its layout, its checks
 * on reading and the comparison of the scene's physics entries with those
 * of the run that wrote it.  What goes into the payload is the
 * simulator's (Checkpoint::OArchive, base/archive.h); this is the
 * envelope.
 *
 * Layout: "SHTRCKPT", version (u32), mesh checksum (u64), threads (u32),
 * the physics entries' length (u64) and text, the payload's length (u64)
 * and bytes, zlib's CRC-32 of everything before it (u32), "SHTRCKPT".
 */
#ifndef shatter_base_checkpoint_file_h
#define shatter_base_checkpoint_file_h

#include <cstdint>
#include <string>
#include <vector>

namespace shatter
{
  namespace Checkpoint
  {
    /** What a checkpoint file holds besides its payload. */
    struct FileHeader
    {
      std::uint32_t version = 0;
      /** Checksum of the mesh (reference positions, connectivity). */
      std::uint64_t mesh_checksum = 0;
      /** Threads of the run that wrote it (a restart with others is
       *  correct but not bitwise identical). */
      std::uint32_t threads = 0;
      /** The simulated time [s] and the steps of the checkpoint (a
       *  restart checks them before it reads the payload). */
      double        time = 0;
      std::uint64_t step = 0;
      /** The scene's physics entries, one "Path/Entry = value" a line. */
      std::string entries;
    };

    /** Throws ExcInput if @p name exists and is not a regular file (a
     *  directory, a device, a pipe), naming its kind. */
    void
    check_regular_file(const std::string &name);

    /** The file's bytes for @p header and @p payload. */
    std::string
    encode(const FileHeader &header, const std::string &payload);

    /**
     * The header and the payload of the file @p name, read and checked:
     * the magic, the @p version this shatter reads, every length against
     * the bytes left, the CRC-32.  Throws ExcInput naming the file and
     * what is wrong.
     */
    std::pair<FileHeader, std::string>
    read(const std::string &name, const std::uint32_t version);

    /**
     * The differences of the physics entries @p now (of this run) from
     * @p then (the text of the run that wrote a checkpoint), one line
     * each: "Path: new, 'v'", "Path: 'a' -> 'b'", "Path: 'v', gone".
     */
    std::vector<std::string>
    changed_entries(const std::string              &then,
                    const std::vector<std::string> &now);
  } // namespace Checkpoint
} // namespace shatter

#endif
