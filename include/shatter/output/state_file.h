/**
 * @file
 * The render state files: a compact, versioned, self-describing binary
 * format that the renderer reads without the simulator (doc/user-guide.md,
 * "Render state files").
 *
 * Layout (little-endian): the magic "SHTRSTAT", a uint32 format version, a
 * uint32 number of arrays, then per array a uint32 name length, the name,
 * a uint8 type (0: float64, 1: uint32, 2: uint8), a uint64 count, and
 * (from version 3 on) a uint64 size and the array's bytes as byte planes
 * (every value's first byte, then every value's second byte, ...) deflated
 * by zlib (up to version 2: the raw data); then the uint32 CRC-32 (zlib's) of
 * everything before it; at the end the magic "SHTREND!" and the uint64 size of
 * the file.  A truncated file (the end magic or the size do not match), a
 * corrupt one (the CRC-32) or a foreign one (the start magic) is rejected with
 * a message naming the file.
 */
#ifndef shatter_output_state_file_h
#define shatter_output_state_file_h

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace shatter
{
  namespace Output
  {
    class StateFile
    {
    public:
      static constexpr std::uint32_t version = 3;

      void
      add(const std::string &name, const std::vector<double> &data);
      void
      add(const std::string &name, const std::vector<std::uint32_t> &data);
      void
      add(const std::string &name, const std::vector<std::uint8_t> &data);

      /** Write to @p file atomically (a temporary name, then renamed). */
      void
      write(const std::string &file) const;

      /** Read @p file; throws std::runtime_error naming the file. */
      static StateFile
      read(const std::string &file);

      bool
      has(const std::string &name) const;
      /** The array @p name; throws naming the file and array if absent or
       *  of another type. */
      const std::vector<double> &
      f64(const std::string &name) const;
      const std::vector<std::uint32_t> &
      u32(const std::string &name) const;
      const std::vector<std::uint8_t> &
      u8(const std::string &name) const;

    private:
      std::string                                       source;
      std::map<std::string, std::vector<double>>        doubles;
      std::map<std::string, std::vector<std::uint32_t>> words;
      std::map<std::string, std::vector<std::uint8_t>>  bytes;
      std::vector<std::pair<std::string, int>>          order;
    };
  } // namespace Output
} // namespace shatter

#endif
