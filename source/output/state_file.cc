#include <shatter/base/file_kind.h>
#include <shatter/output/manifest.h>
#include <shatter/output/state_file.h>

#include <zlib.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

using namespace dealii;

namespace shatter
{
  namespace Output
  {
    namespace
    {
      const char start_magic[8] = {'S', 'H', 'T', 'R', 'S', 'T', 'A', 'T'};
      const char end_magic[8]   = {'S', 'H', 'T', 'R', 'E', 'N', 'D', '!'};

      template <typename T>
      void
      put(std::string &out, const T &v)
      {
        out.append(reinterpret_cast<const char *>(&v), sizeof(T));
      }

      /**
       * Byte planes of @p n values of @p width bytes (all first bytes, then
       * all second bytes, ...): the exponents and high mantissa bytes of
       * neighbouring nodes' coordinates repeat, and deflate finds them.
       */
      std::string
      shuffle(const char *data, const std::size_t n, const std::size_t width)
      {
        std::string out(n * width, '\0');
        for (std::size_t b = 0; b < width; ++b)
          for (std::size_t i = 0; i < n; ++i)
            out[b * n + i] = data[i * width + b];
        return out;
      }

      void
      unshuffle(const std::string &in,
                char              *data,
                const std::size_t  n,
                const std::size_t  width)
      {
        for (std::size_t b = 0; b < width; ++b)
          for (std::size_t i = 0; i < n; ++i)
            data[i * width + b] = in[b * n + i];
      }
    } // namespace

    void
    StateFile::add(const std::string &name, const std::vector<double> &data)
    {
      doubles[name] = data;
      order.emplace_back(name, 0);
    }

    void
    StateFile::add(const std::string                &name,
                   const std::vector<std::uint32_t> &data)
    {
      words[name] = data;
      order.emplace_back(name, 1);
    }

    void
    StateFile::add(const std::string               &name,
                   const std::vector<std::uint8_t> &data)
    {
      bytes[name] = data;
      order.emplace_back(name, 2);
    }

    void
    StateFile::write(const std::string &file) const
    {
      std::string out;
      out.append(start_magic, 8);
      put(out, version);
      put(out, std::uint32_t(order.size()));
      for (const auto &[name, type] : order)
        {
          put(out, std::uint32_t(name.size()));
          out.append(name);
          put(out, std::uint8_t(type));
          const void   *data  = nullptr;
          std::uint64_t count = 0, size = 0;
          if (type == 0)
            {
              const auto &v = doubles.at(name);
              data          = v.data();
              count         = v.size();
              size          = count * sizeof(double);
            }
          else if (type == 1)
            {
              const auto &v = words.at(name);
              data          = v.data();
              count         = v.size();
              size          = count * sizeof(std::uint32_t);
            }
          else
            {
              const auto &v = bytes.at(name);
              data          = v.data();
              count         = v.size();
              size          = count;
            }
          put(out, count);
          // Version 3: the byte planes, deflated (zlib's fastest level).
          if (count == 0)
            {
              put(out, std::uint64_t(0));
              continue;
            }
          const std::string planes =
            shuffle(static_cast<const char *>(data), count, size / count);
          uLongf      packed_size = compressBound(planes.size());
          std::string packed(packed_size, '\0');
          if (compress2(reinterpret_cast<Bytef *>(packed.data()),
                        &packed_size,
                        reinterpret_cast<const Bytef *>(planes.data()),
                        planes.size(),
                        Z_BEST_SPEED) != Z_OK)
            throw std::runtime_error("zlib could not compress the array '" +
                                     name + "' of the state file '" + file +
                                     "'");
          put(out, std::uint64_t(packed_size));
          out.append(packed.data(), packed_size);
        }
      put(out,
          std::uint32_t(crc32_z(crc32(0L, Z_NULL, 0),
                                reinterpret_cast<const Bytef *>(out.data()),
                                static_cast<z_size_t>(out.size()))));
      out.append(end_magic, 8);
      put(out, std::uint64_t(out.size() + sizeof(std::uint64_t)));

      const std::string tmp = file + ".tmp";
      {
        std::ofstream f(tmp, std::ios::binary);
        f.write(out.data(), out.size());
        if (!f)
          throw std::runtime_error("cannot write the state file '" + tmp + "'");
      }
      if (std::rename(tmp.c_str(), file.c_str()) != 0)
        throw std::runtime_error("cannot rename '" + tmp + "' to '" + file +
                                 "'");
      Manifest::note(file);
    }

    StateFile
    StateFile::read(const std::string &file)
    {
      const std::string kind = Files::irregular_kind(file);
      if (!kind.empty())
        throw std::runtime_error("'" + file + "' is " + kind +
                                 ", not a shatter state file");
      std::ifstream f(file, std::ios::binary);
      if (!f)
        throw std::runtime_error("cannot open the state file '" + file + "'");
      std::stringstream ss;
      ss << f.rdbuf();
      const std::string in   = ss.str();
      auto              fail = [&](const std::string &what) -> void {
        throw std::runtime_error(
          "'" + file + "' is not a valid shatter state file: " + what);
      };
      if (in.size() < 8 + 8 + 16 || std::memcmp(in.data(), start_magic, 8) != 0)
        fail("it does not start with the magic SHTRSTAT (a foreign file)");
      std::uint64_t stated = 0;
      std::memcpy(&stated, in.data() + in.size() - 8, 8);
      if (std::memcmp(in.data() + in.size() - 16, end_magic, 8) != 0 ||
          stated != in.size())
        fail("it is truncated (" + std::to_string(in.size()) +
             " bytes; the end "
             "marker is missing or states another size)");
      // The CRC-32 of everything before it (format version 2 on).
      std::uint32_t v0 = 0;
      std::memcpy(&v0, in.data() + 8, 4);
      std::size_t data_end = in.size() - 16;
      if (v0 >= 2)
        {
          if (in.size() < 8 + 8 + 16 + 4)
            fail("it is too short for its checksum");
          data_end -= 4;
          std::uint32_t stored = 0;
          std::memcpy(&stored, in.data() + data_end, 4);
          const auto computed =
            std::uint32_t(crc32_z(crc32(0L, Z_NULL, 0),
                                  reinterpret_cast<const Bytef *>(in.data()),
                                  static_cast<z_size_t>(data_end)));
          if (stored != computed)
            fail("its CRC-32 does not match its contents (the file is corrupt: "
                 "written by a failing disk, or changed after the run)");
        }
      std::size_t pos  = 8;
      auto        take = [&](void *dst, const std::size_t n) {
        if (pos + n > data_end)
          fail("an array runs past the end of the data");
        std::memcpy(dst, in.data() + pos, n);
        pos += n;
      };
      std::uint32_t v = 0, n_arrays = 0;
      take(&v, 4);
      if (v < 1 || v > version)
        fail("format version " + std::to_string(v) +
             ", this reader knows 1 to " + std::to_string(version));
      take(&n_arrays, 4);
      StateFile s;
      s.source = file;
      for (std::uint32_t a = 0; a < n_arrays; ++a)
        {
          std::uint32_t l = 0;
          take(&l, 4);
          if (l > 256)
            fail("an array name is " + std::to_string(l) + " bytes long");
          std::string name(l, ' ');
          take(name.data(), l);
          std::uint8_t  type  = 0;
          std::uint64_t count = 0;
          take(&type, 1);
          take(&count, 8);
          const std::size_t width = type == 0 ? 8 :
                                    type == 1 ? 4 :
                                    type == 2 ? 1 :
                                                0;
          if (width == 0)
            fail("array '" + name + "' has the unknown type " +
                 std::to_string(type));
          // The array's bytes: raw up to version 2, deflated byte planes
          // from version 3 on.
          char *dst    = nullptr;
          auto  target = [&]() -> char  *{
            if (count > std::uint64_t(1) << 40)
              fail("array '" + name + "' states " + std::to_string(count) +
                   " values");
            if (type == 0)
              {
                s.doubles[name].resize(count);
                return reinterpret_cast<char *>(s.doubles[name].data());
              }
            if (type == 1)
              {
                s.words[name].resize(count);
                return reinterpret_cast<char *>(s.words[name].data());
              }
            s.bytes[name].resize(count);
            return reinterpret_cast<char *>(s.bytes[name].data());
          };
          if (v < 3)
            {
              if (count > (in.size() - pos) / width)
                fail("array '" + name +
                     "' states more data than the file holds");
              dst = target();
              take(dst, count * width);
            }
          else
            {
              std::uint64_t packed = 0;
              take(&packed, 8);
              // Deflate packs at most about 1032:1.
              if (packed > data_end - pos ||
                  count > (packed + 64) * 1100 / width)
                fail("array '" + name +
                     "' states more data than the file holds");
              dst = target();
              if (count == 0)
                {
                  pos += packed;
                  s.order.emplace_back(name, type);
                  continue;
                }
              std::string planes(count * width, '\0');
              uLongf      unpacked = planes.size();
              if (uncompress(reinterpret_cast<Bytef *>(planes.data()),
                             &unpacked,
                             reinterpret_cast<const Bytef *>(in.data() + pos),
                             packed) != Z_OK ||
                  unpacked != planes.size())
                fail("array '" + name + "' does not inflate to its " +
                     std::to_string(count) + " values");
              pos += packed;
              unshuffle(planes, dst, count, width);
            }
          s.order.emplace_back(name, type);
        }
      return s;
    }

    bool
    StateFile::has(const std::string &name) const
    {
      return doubles.count(name) || words.count(name) || bytes.count(name);
    }

    const std::vector<double> &
    StateFile::f64(const std::string &name) const
    {
      const auto it = doubles.find(name);
      if (it == doubles.end())
        throw std::runtime_error("'" + source + "' has no float64 array '" +
                                 name + "'");
      return it->second;
    }

    const std::vector<std::uint32_t> &
    StateFile::u32(const std::string &name) const
    {
      const auto it = words.find(name);
      if (it == words.end())
        throw std::runtime_error("'" + source + "' has no uint32 array '" +
                                 name + "'");
      return it->second;
    }

    const std::vector<std::uint8_t> &
    StateFile::u8(const std::string &name) const
    {
      const auto it = bytes.find(name);
      if (it == bytes.end())
        throw std::runtime_error("'" + source + "' has no uint8 array '" +
                                 name + "'");
      return it->second;
    }
  } // namespace Output
} // namespace shatter
