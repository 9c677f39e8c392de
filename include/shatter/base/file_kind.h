/**
 * @file
 * What a path names when it is not a regular file, in the words of an
 * error message: a file the program reads (a checkpoint, a state file)
 * must be refused by its kind before it is opened (a directory reads as
 * empty, a device such as /dev/urandom never ends).
 */
#ifndef shatter_base_file_kind_h
#define shatter_base_file_kind_h

#include <filesystem>
#include <string>

namespace shatter
{
  namespace Files
  {
    /** "" for a regular file (or a link to one) and for a path that does
     *  not exist; otherwise "a directory", "a device", "a named pipe", "a
     *  socket" or "not a regular file". */
    inline std::string
    irregular_kind(const std::string &path)
    {
      namespace fs = std::filesystem;
      std::error_code ec;
      const auto      s = fs::status(path, ec);
      if (ec || !fs::exists(s) || fs::is_regular_file(s))
        return "";
      if (fs::is_directory(s))
        return "a directory";
      if (fs::is_character_file(s) || fs::is_block_file(s))
        return "a device";
      if (fs::is_fifo(s))
        return "a named pipe";
      if (fs::is_socket(s))
        return "a socket";
      return "not a regular file";
    }
  } // namespace Files
} // namespace shatter

#endif
