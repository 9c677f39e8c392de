#include <deal.II/base/utilities.h>

#include <shatter/base/exceptions.h>
#include <shatter/base/parameters.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

using namespace dealii;

namespace shatter
{
  std::string
  message_of(const std::exception &e)
  {
    if (const auto *d = dynamic_cast<const dealii::ExceptionBase *>(&e))
      {
        std::ostringstream out;
        d->print_info(out);
        std::string s = out.str();
        while (!s.empty() && (s.back() == '\n' || s.back() == ' '))
          s.pop_back();
        while (!s.empty() && (s.front() == '\n' || s.front() == ' '))
          s.erase(s.begin());
        return s;
      }
    return e.what();
  }

  namespace Parameters
  {
    InputFile::InputFile(const std::string              &filename,
                         const std::vector<std::string> &overrides)
      : filename(filename)
      , overrides(overrides)
    {
      std::error_code ec;
      AssertThrow(!std::filesystem::exists(filename, ec) ||
                    std::filesystem::is_regular_file(filename, ec),
                  ExcInput(
                    "parameter file '" + filename +
                    "' is not a regular file (a folder, device or fifo)"));
      std::ifstream in(filename);
      AssertThrow(in,
                  ExcInput("cannot open parameter file '" + filename + "'"));
      std::ostringstream s;
      s << in.rdbuf();
      text = s.str();
      // A UTF-8 byte-order mark (some editors write one) is not a parse error.
      if (text.compare(0, 3, "\xEF\xBB\xBF") == 0)
        text.erase(0, 3);
      check_includes(filename, text, {});
      check_duplicates(filename, text);
      for (const auto &o : overrides)
        {
          const auto eq = o.find('=');
          if (eq != std::string::npos)
            check_value("--set '" +
                          o.substr(0, std::min<std::size_t>(eq, 200)) + "=...'",
                        Utilities::trim(o.substr(0, eq)),
                        Utilities::trim(o.substr(eq + 1)));
        }
    }

    void
    InputFile::check_duplicates(const std::string &file,
                                const std::string &content)
    {
      auto squeeze = [](const std::string &in) {
        std::string r;
        bool        space = false;
        for (const char c : in)
          if (c == ' ' || c == '\t')
            space = true;
          else
            {
              if (space && !r.empty())
                r += ' ';
              r += c;
              space = false;
            }
        return r;
      };
      std::vector<std::string>            path;
      std::map<std::string, unsigned int> first_line;
      std::istringstream                  in(content);
      std::string                         line;
      unsigned int                        number = 0;
      while (std::getline(in, line))
        {
          const unsigned int start = ++number;
          // A trailing backslash continues the line (deal.II's rule).
          std::string logical = Utilities::trim(line);
          while (!logical.empty() && logical.back() == '\\' &&
                 std::getline(in, line))
            {
              logical.pop_back();
              logical = Utilities::trim(logical + " " + Utilities::trim(line));
              ++number;
            }
          const auto hash = logical.find('#');
          if (hash != std::string::npos)
            logical.erase(hash);
          const std::string t = squeeze(Utilities::trim(logical));
          if (t.rfind("subsection ", 0) == 0)
            path.push_back(t.substr(11));
          else if (t == "end")
            {
              if (!path.empty())
                path.pop_back();
            }
          else if (t.rfind("set ", 0) == 0)
            {
              const auto eq = t.find('=');
              if (eq == std::string::npos)
                continue; // deal.II reports the malformed line itself
              std::string key;
              for (const auto &p : path)
                key += p + "/";
              const std::string entry = Utilities::trim(t.substr(4, eq - 4));
              check_value(file + ":" + std::to_string(start),
                          entry,
                          Utilities::trim(t.substr(eq + 1)));
              key += entry;
              const auto [it, inserted] = first_line.emplace(key, start);
              AssertThrow(
                inserted,
                ExcInput(
                  file + ":" + std::to_string(start) + ": 'set " + entry +
                  "' repeats the entry of line " + std::to_string(it->second) +
                  (path.empty() ?
                     std::string(" at the top level") :
                     " in subsection '" +
                       key.substr(0, key.size() - entry.size() - 1) + "'") +
                  " (deal.II would keep the last silently); accepted: each "
                  "entry once per subsection -- delete one of the two, or "
                  "override from the command line with --set"));
            }
        }
    }

    void
    InputFile::check_value(const std::string &where,
                           const std::string &entry,
                           const std::string &value)
    {
      // A 10 MB value was echoed whole into the error deal.II gives.
      constexpr std::size_t longest = 65536;
      AssertThrow(value.size() <= longest,
                  ExcInput(
                    where + ": the value of '" + entry + "' is " +
                    std::to_string(value.size()) + " characters long ('" +
                    value.substr(0, 40) + "...'); accepted: at most " +
                    std::to_string(longest) +
                    " characters (long data belong in a mesh or data file)"));
      // inf, nan or 1e999 as a number: no entry accepts it.
      std::string token;
      auto        check = [&](const std::string &t) {
        if (t.empty())
          return;
        char        *end = nullptr;
        const double d   = std::strtod(t.c_str(), &end);
        AssertThrow(end == nullptr || *end != '\0' || std::isfinite(d),
                    ExcInput(
                      where + ": '" + entry + "' = '" + value + "': '" + t +
                      "' is not a finite number; accepted: finite numbers (an "
                             "end time, a size, a speed)"));
      };
      for (const char c : value)
        if (c == ',' || c == ';' || c == ' ' || c == '\t' || c == ':')
          {
            check(token);
            token.clear();
          }
        else
          token += c;
      check(token);
    }

    void
    InputFile::check_includes(const std::string              &file,
                              const std::string              &content,
                              const std::vector<std::string> &chain)
    {
      // deal.II's ParameterHandler follows 'include FILE' lines by
      // recursion: a file that includes itself, directly or through
      // others, overflowed the stack (segmentation fault).
      std::error_code ec;
      const auto here = std::filesystem::weakly_canonical(file, ec).string();
      std::vector<std::string> next = chain;
      next.push_back(here);
      std::istringstream in(content);
      std::string        line;
      for (unsigned int number = 1; std::getline(in, line); ++number)
        {
          const std::string t = Utilities::trim(line);
          if (t.compare(0, 8, "include ") != 0 &&
              t.compare(0, 8, "include\t") != 0)
            continue;
          const std::string name = Utilities::trim(t.substr(8));
          const auto        target =
            std::filesystem::weakly_canonical(name, ec).string();
          for (const auto &c : next)
            if (c == target)
              {
                std::string cycle;
                for (const auto &d : next)
                  cycle += d + " -> ";
                throw ExcInput(
                  file + ":" + std::to_string(number) + ": 'include " + name +
                  "' makes a cycle (" + cycle + target +
                  "); accepted: a file that does not include itself");
              }
          AssertThrow(next.size() < 32,
                      ExcInput(file + ":" + std::to_string(number) +
                               ": includes nested deeper than 32 files"));
          std::ifstream f(name);
          if (!f || !std::filesystem::is_regular_file(name, ec))
            continue; // deal.II names a missing file itself
          std::ostringstream s;
          s << f.rdbuf();
          check_includes(name, s.str(), next);
        }
    }

    InputFile
    InputFile::from_string(const std::string &text, const std::string &name)
    {
      InputFile f;
      f.filename = name;
      f.text     = text;
      return f;
    }

    std::string
    InputFile::directory() const
    {
      const auto p = filename.find_last_of('/');
      return p == std::string::npos ? std::string(".") : filename.substr(0, p);
    }

    void
    InputFile::parse(ParameterHandler &prm, const bool skip_undefined) const
    {
      try
        {
          std::istringstream in(text);
          prm.parse_input(in, filename, "", skip_undefined);
        }
      catch (const std::exception &e)
        {
          // Never echo more than a screenful of a value.
          std::string m = message_of(e);
          if (m.size() > 2000)
            m = m.substr(0, 2000) + "... (" + std::to_string(m.size() - 2000) +
                " more characters)";
          throw ExcInput("error in parameter file: " + m);
        }

      for (const auto &o : overrides)
        {
          const auto eq = o.find('=');
          AssertThrow(eq != std::string::npos,
                      ExcInput("--set '" + o +
                               "': expected \"Subsection/Entry=value\""));
          const auto path = Utilities::split_string_list(o.substr(0, eq), '/');
          const std::string value = Utilities::trim(o.substr(eq + 1));
          AssertThrow(!path.empty() && !Utilities::trim(path.back()).empty(),
                      ExcInput("--set '" + o +
                               "': no entry before '='; expected "
                               "\"Subsection/Entry=value\", e.g. "
                               "\"Simulation/End time=0.01\""));
          unsigned int depth = 0;
          try
            {
              for (unsigned int i = 0; i + 1 < path.size(); ++i, ++depth)
                prm.enter_subsection(path[i]);
              prm.set(path.back(), value);
            }
          catch (const std::exception &e)
            {
              for (unsigned int i = 0; i < depth; ++i)
                prm.leave_subsection();
              if (skip_undefined)
                continue;
              throw ExcInput("--set '" + o + "': " + message_of(e));
            }
          for (unsigned int i = 0; i < depth; ++i)
            prm.leave_subsection();
        }
    }

    std::string
    InputFile::where(const std::string &path, const std::string &entry) const
    {
      const auto want = path.empty() ? std::vector<std::string>() :
                                       Utilities::split_string_list(path, '/');
      std::vector<std::string> current;
      std::istringstream       in(text);
      std::string              line;
      unsigned int             number  = 0;
      auto                     squeeze = [](std::string s) {
        std::string r;
        bool        space = false;
        for (char c : s)
          if (c == ' ' || c == '\t')
            space = true;
          else
            {
              if (space && !r.empty())
                r += ' ';
              r += c;
              space = false;
            }
        return r;
      };
      while (std::getline(in, line))
        {
          ++number;
          const auto hash = line.find('#');
          if (hash != std::string::npos)
            line.erase(hash);
          line = squeeze(Utilities::trim(line));
          if (line.rfind("subsection ", 0) == 0)
            current.push_back(squeeze(line.substr(11)));
          else if (line == "end" && !current.empty())
            current.pop_back();
          else if (line.rfind("set ", 0) == 0 && current == want)
            {
              const auto eq = line.find('=');
              if (eq != std::string::npos &&
                  Utilities::trim(line.substr(4, eq - 4)) == entry)
                return filename + ":" + std::to_string(number);
            }
        }
      return filename;
    }

    Point<3>
    parse_point(const std::string &s, const std::string &what)
    {
      const auto parts = Utilities::split_string_list(s, ',');
      AssertThrow(parts.size() == 3,
                  ExcInput(what +
                           ": expected three numbers \"x, y, z\", got '" + s +
                           "'"));
      Point<3> p;
      for (unsigned int d = 0; d < 3; ++d)
        {
          try
            {
              p[d] = Utilities::string_to_double(parts[d]);
            }
          catch (...)
            {
              throw ExcInput(what + ": '" + parts[d] + "' is not a number");
            }
        }
      return p;
    }

    std::vector<Point<3>>
    parse_point_list(const std::string &s, const std::string &what)
    {
      std::vector<Point<3>> points;
      for (const auto &p : Utilities::split_string_list(s, ';'))
        if (!p.empty())
          points.push_back(parse_point(p, what));
      return points;
    }

    std::vector<std::string>
    parse_names(const std::string &s)
    {
      std::vector<std::string> names;
      for (const auto &n : Utilities::split_string_list(s, ','))
        if (!n.empty())
          names.push_back(n);
      return names;
    }

    Patterns::List
    vector_pattern()
    {
      return Patterns::List(Patterns::Double(), 3, 3, ",");
    }

    std::string
    resolve_path(const std::string &path, const std::string &directory)
    {
      if (path.empty() || path[0] == '/')
        return path;
      return directory + "/" + path;
    }

    std::string
    get_required_selection(ParameterHandler  &prm,
                           const InputFile   &input,
                           const std::string &path,
                           const std::string &entry,
                           const std::string &options)
    {
      const std::string value = Utilities::trim(prm.get(entry));
      const auto        list  = Utilities::split_string_list(options, '|');
      std::string       accepted;
      for (const auto &o : list)
        accepted += (accepted.empty() ? "" : ", ") + o;
      if (value.empty())
        throw_entry_error(input,
                          path,
                          entry,
                          "required; accepted: " + accepted);
      if (std::find(list.begin(), list.end(), value) == list.end())
        throw_entry_error(input,
                          path,
                          entry,
                          "'" + value +
                            "' is not accepted; accepted: " + accepted);
      return value;
    }

    void
    throw_entry_error(const InputFile   &input,
                      const std::string &path,
                      const std::string &entry,
                      const std::string &message)
    {
      throw ExcInput(input.where(path, entry) + ": entry '" +
                     (path.empty() ? entry : path + "/" + entry) +
                     "': " + message);
    }
  } // namespace Parameters
} // namespace shatter
