#include <shatter/output/manifest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>

using namespace dealii;

namespace shatter
{
  namespace Output
  {
    namespace Manifest
    {
      namespace
      {
        namespace fs = std::filesystem;

        std::string
        canonical(const std::string &dir)
        {
          std::error_code ec;
          const auto      c = fs::weakly_canonical(fs::absolute(dir), ec);
          return (ec ? fs::absolute(dir) : c).lexically_normal().string();
        }

        struct Open
        {
          std::set<std::string> listed;
          std::ofstream         out;
        };

        std::mutex                  mutex;
        std::map<std::string, int>  locks;   // canonical folder -> fd
        std::map<std::string, Open> folders; // canonical folder -> manifest

        /** @p path relative to @p dir, or empty if it is not inside. */
        std::string
        inside(const std::string &dir, const std::string &path)
        {
          const auto rel = fs::path(canonical(path)).lexically_relative(dir);
          const auto s   = rel.string();
          if (s.empty() || s == "." || s.rfind("..", 0) == 0 ||
              rel.is_absolute())
            return {};
          return s;
        }

        bool
        safe(const std::string &rel)
        {
          if (rel.empty() || fs::path(rel).is_absolute())
            return false;
          for (const auto &part : fs::path(rel))
            if (part == "..")
              return false;
          return rel != file_name && rel != lock_name;
        }
      } // namespace

      bool
      lock(const std::string &dir)
      {
        const std::string           c = canonical(dir);
        std::lock_guard<std::mutex> guard(mutex);
        if (locks.count(c))
          return false;
        const std::string file = (fs::path(c) / lock_name).string();
        const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
        if (fd < 0)
          throw std::runtime_error("cannot create the lock file '" + file +
                                   "': " + std::strerror(errno));
        if (::flock(fd, LOCK_EX | LOCK_NB) != 0)
          {
            char    pid[32] = {0};
            ssize_t n       = ::pread(fd, pid, sizeof(pid) - 1, 0);
            ::close(fd);
            std::string who =
              n > 0 ? std::string(pid, std::min<ssize_t>(n, 31)) : "";
            who.erase(std::remove(who.begin(), who.end(), '\n'), who.end());
            // The run that started this process (Render after run) holds it.
            if (!who.empty() && who == std::to_string(::getppid()))
              return false;
            throw std::runtime_error(
              "another shatter run" +
              (who.empty() ? std::string() : " (process " + who + ")") +
              " is writing into '" + dir +
              "'; wait for it to end, or choose another "
              "Simulation/Output directory");
          }
        const std::string pid = std::to_string(::getpid()) + "\n";
        if (::ftruncate(fd, 0) == 0)
          {
            [[maybe_unused]] const auto w =
              ::pwrite(fd, pid.data(), pid.size(), 0);
          }
        locks[c] = fd;
        return true;
      }

      void
      release(const std::string &dir)
      {
        const std::string           c = canonical(dir);
        std::lock_guard<std::mutex> guard(mutex);
        const auto                  it = locks.find(c);
        if (it == locks.end())
          return;
        ::flock(it->second, LOCK_UN);
        ::close(it->second);
        locks.erase(it);
        std::error_code ec;
        fs::remove(fs::path(c) / lock_name, ec);
      }

      std::vector<std::string>
      read(const std::string &dir)
      {
        std::vector<std::string> v;
        std::ifstream            in(fs::path(dir) / file_name);
        std::string              line;
        while (std::getline(in, line))
          if (!line.empty())
            v.push_back(line);
        return v;
      }

      bool
      exists(const std::string &dir)
      {
        return fs::is_regular_file(fs::path(dir) / file_name);
      }

      void
      open(const std::string &dir, const bool append)
      {
        const std::string           c = canonical(dir);
        std::lock_guard<std::mutex> guard(mutex);
        Open                       &o = folders[c];
        o.listed.clear();
        if (append)
          for (const auto &p : read(c))
            o.listed.insert(p);
        o.out.close();
        o.out.open((fs::path(c) / file_name).string(),
                   append ? std::ios::app : std::ios::trunc);
        if (!o.out)
          throw std::runtime_error("cannot write the manifest '" +
                                   (fs::path(c) / file_name).string() + "'");
      }

      void
      close(const std::string &dir)
      {
        std::lock_guard<std::mutex> guard(mutex);
        folders.erase(canonical(dir));
      }

      void
      note(const std::string &file)
      {
        std::lock_guard<std::mutex> guard(mutex);
        if (folders.empty())
          return;
        for (auto &[dir, o] : folders)
          {
            const std::string rel = inside(dir, file);
            if (rel.empty() || !safe(rel))
              continue;
            if (o.listed.insert(rel).second)
              o.out << rel << '\n' << std::flush;
            return;
          }
      }

      std::size_t
      remove_listed(const std::string &dir)
      {
        const auto            listed = read(dir);
        std::size_t           n      = 0;
        std::set<std::string> parents;
        for (const auto &rel : listed)
          {
            if (!safe(rel))
              continue;
            const fs::path  p = fs::path(dir) / rel;
            std::error_code ec;
            if (fs::is_regular_file(fs::symlink_status(p, ec)) ||
                fs::is_symlink(p))
              n += fs::remove(p, ec);
            for (auto q = fs::path(rel).parent_path(); !q.empty();
                 q      = q.parent_path())
              parents.insert(q.string());
          }
        // Deepest folders first (longer paths sort after their parents).
        std::vector<std::string> order(parents.begin(), parents.end());
        std::sort(order.begin(),
                  order.end(),
                  [](const std::string &a, const std::string &b) {
                    return a.size() > b.size();
                  });
        for (const auto &q : order)
          {
            std::error_code ec;
            const fs::path  p = fs::path(dir) / q;
            if (fs::is_directory(p, ec) && fs::is_empty(p, ec))
              fs::remove(p, ec);
          }
        std::error_code ec;
        fs::remove(fs::path(dir) / file_name, ec);
        return n;
      }
    } // namespace Manifest
  }   // namespace Output
} // namespace shatter
