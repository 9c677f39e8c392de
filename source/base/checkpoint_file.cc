#include <shatter/base/checkpoint_file.h>
#include <shatter/base/exceptions.h>
#include <shatter/base/file_kind.h>

#include <zlib.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

using namespace dealii;

namespace shatter
{
  namespace Checkpoint
  {
    namespace
    {
      constexpr char magic[9] = "SHTRCKPT";

      std::uint32_t
      crc(const std::string &bytes, const std::size_t n)
      {
        return static_cast<std::uint32_t>(
          crc32_z(crc32(0L, Z_NULL, 0),
                  reinterpret_cast<const Bytef *>(bytes.data()),
                  static_cast<z_size_t>(n)));
      }
    } // namespace

    void
    check_regular_file(const std::string &name)
    {
      const std::string kind = Files::irregular_kind(name);
      if (!kind.empty())
        throw ExcInput("--restart: '" + name + "' is " + kind +
                       ", not a checkpoint; a run writes checkpoint.bin as "
                       "a file in its output folder");
    }

    std::string
    encode(const FileHeader &header, const std::string &payload)
    {
      std::string file(magic, 8);
      auto        put = [&](const auto &x) {
        file.append(reinterpret_cast<const char *>(&x), sizeof(x));
      };
      put(header.version);
      put(header.mesh_checksum);
      put(header.threads);
      put(header.time);
      put(header.step);
      put(static_cast<std::uint64_t>(header.entries.size()));
      file += header.entries;
      put(static_cast<std::uint64_t>(payload.size()));
      file += payload;
      // zlib's CRC-32 of everything before it.
      put(crc(file, file.size()));
      file.append(magic, 8);
      return file;
    }

    std::pair<FileHeader, std::string>
    read(const std::string &name, const std::uint32_t version)
    {
      std::ifstream in(name, std::ios::binary);
      AssertThrow(in, ExcInput("--restart: cannot read '" + name + "'"));
      const std::string file((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
      AssertThrow(file.size() >= 8 + 4 && file.compare(0, 8, magic) == 0,
                  ExcInput("--restart: '" + name +
                           "' is not a shatter checkpoint"));
      FileHeader h;
      std::memcpy(&h.version, file.data() + 8, 4);
      AssertThrow(h.version == version,
                  ExcInput("--restart: '" + name + "' has version " +
                           std::to_string(h.version) + "; this shatter reads " +
                           std::to_string(version)));
      const auto truncated =
        ExcInput("--restart: '" + name +
                 "' is truncated (the run stopped while writing it?)");
      std::size_t pos  = 12;
      auto        take = [&](void *dst, const std::size_t n) {
        AssertThrow(n <= file.size() && pos <= file.size() - n, truncated);
        std::memcpy(dst, file.data() + pos, n);
        pos += n;
      };
      std::uint32_t stored_crc = 0;
      std::uint64_t n_entries = 0, size = 0;
      take(&h.mesh_checksum, 8);
      take(&h.threads, 4);
      take(&h.time, 8);
      take(&h.step, 8);
      take(&n_entries, 8);
      AssertThrow(n_entries <= file.size() - pos, truncated);
      h.entries = file.substr(pos, n_entries);
      pos += n_entries;
      take(&size, 8);
      AssertThrow(size <= file.size() - pos, truncated);
      const std::size_t payload_at = pos;
      pos += size;
      const std::size_t crc_at = pos;
      take(&stored_crc, 4);
      AssertThrow(file.size() == pos + 8 && file.compare(pos, 8, magic) == 0,
                  truncated);
      AssertThrow(stored_crc == crc(file, crc_at),
                  ExcInput(
                    "--restart: '" + name +
                    "' is corrupt: its CRC-32 does not match its contents "
                    "(changed after it was written, or a failing disk); "
                    "restart from an intact copy or run again"));
      return {h, file.substr(payload_at, size)};
    }

    std::vector<std::string>
    changed_entries(const std::string              &then_text,
                    const std::vector<std::string> &now)
    {
      std::map<std::string, std::string> then, now_;
      auto                               split = [](const std::string &line) {
        const auto eq = line.find(" = ");
        return eq == std::string::npos ?
                                               std::make_pair(line, std::string()) :
                                               std::make_pair(line.substr(0, eq), line.substr(eq + 3));
      };
      std::istringstream es(then_text);
      std::string        line;
      while (std::getline(es, line))
        if (!line.empty())
          then.insert(split(line));
      for (const auto &e : now)
        now_.insert(split(e));
      std::vector<std::string> changes;
      for (const auto &[k, v] : now_)
        {
          const auto it = then.find(k);
          if (it == then.end())
            changes.push_back(k + ": new, '" + v + "'");
          else if (it->second != v)
            changes.push_back(k + ": '" + it->second + "' -> '" + v + "'");
        }
      for (const auto &[k, v] : then)
        if (!now_.count(k))
          changes.push_back(k + ": '" + v + "', gone");
      return changes;
    }
  } // namespace Checkpoint
} // namespace shatter
