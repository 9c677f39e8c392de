/**
 * @file
 * A small binary archive for checkpoints: one `serialize(Archive &ar)`
 * member per class lists its state as `ar & a & b & ...`, and the same
 * function writes (OArchive) and reads (IArchive) it, as with
 * boost::serialization.  Trivially copyable values and vectors of them are
 * copied byte for byte (a restart continues bitwise identically); strings,
 * vectors of other types, unordered maps (sorted by key, so the file does
 * not depend on the hash order) and classes with a serialize member are
 * handled element by element.  The reader checks every length against the
 * bytes left, so a truncated or foreign file is an error, never a crash.
 */
#ifndef shatter_base_archive_h
#define shatter_base_archive_h

#include <shatter/base/exceptions.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <vector>

namespace shatter
{
  namespace Checkpoint
  {
    template <typename T>
    struct is_vector : std::false_type
    {};
    template <typename T, typename A>
    struct is_vector<std::vector<T, A>> : std::true_type
    {};
    template <typename T>
    struct is_unordered_map : std::false_type
    {};
    template <typename K, typename V, typename H, typename E, typename A>
    struct is_unordered_map<std::unordered_map<K, V, H, E, A>> : std::true_type
    {};

    /** Writes into a byte buffer. */
    class OArchive
    {
    public:
      static constexpr bool loading = false;

      template <typename T>
      OArchive &
      operator&(T &x)
      {
        save(x);
        return *this;
      }

      const std::string &
      bytes() const
      {
        return buffer;
      }

    private:
      std::string buffer;

      void
      raw(const void *p, const std::size_t n)
      {
        buffer.append(static_cast<const char *>(p), n);
      }

      template <typename T>
      void
      save(T &x)
      {
        if constexpr (is_vector<T>::value)
          {
            std::uint64_t n = x.size();
            raw(&n, sizeof(n));
            using E = typename T::value_type;
            if constexpr (std::is_trivially_copyable_v<E> &&
                          !std::is_same_v<E, bool>)
              raw(x.data(), n * sizeof(E));
            else
              for (auto &e : x)
                {
                  E copy = e;
                  save(copy);
                }
          }
        else if constexpr (std::is_same_v<T, std::string>)
          {
            std::uint64_t n = x.size();
            raw(&n, sizeof(n));
            raw(x.data(), n);
          }
        else if constexpr (is_unordered_map<T>::value)
          {
            std::vector<
              std::pair<typename T::key_type, typename T::mapped_type>>
              v(x.begin(), x.end());
            std::sort(v.begin(), v.end(), [](const auto &a, const auto &b) {
              return a.first < b.first;
            });
            std::uint64_t n = v.size();
            raw(&n, sizeof(n));
            for (auto &kv : v)
              {
                save(kv.first);
                save(kv.second);
              }
          }
        else if constexpr (std::is_trivially_copyable_v<T>)
          raw(&x, sizeof(T));
        else
          x.serialize(*this);
      }
    };

    /** Reads from a byte buffer; throws ExcInput naming @p name when short. */
    class IArchive
    {
    public:
      static constexpr bool loading = true;

      IArchive(const std::string &bytes, const std::string &name)
        : data(bytes)
        , name(name)
      {}

      template <typename T>
      IArchive &
      operator&(T &x)
      {
        load(x);
        return *this;
      }

      /** Bytes not read yet. */
      std::size_t
      remaining() const
      {
        return data.size() - position;
      }

    private:
      const std::string &data;
      const std::string  name;
      std::size_t        position = 0;

      void
      raw(void *p, const std::size_t n)
      {
        AssertThrow(n <= remaining(),
                    ExcInput("checkpoint '" + name +
                             "' is truncated or not a checkpoint of this scene "
                             "(it ends inside its data)"));
        // An empty vector's data() may be null: memcpy's arguments must
        // not be, even for no bytes.
        if (n > 0)
          std::memcpy(p, data.data() + position, n);
        position += n;
      }

      std::uint64_t
      length(const std::size_t element_size)
      {
        std::uint64_t n = 0;
        raw(&n, sizeof(n));
        AssertThrow(n <= remaining() / std::max<std::size_t>(element_size, 1),
                    ExcInput("checkpoint '" + name +
                             "' is corrupt (a length larger than the file)"));
        return n;
      }

      template <typename T>
      void
      load(T &x)
      {
        if constexpr (is_vector<T>::value)
          {
            using E = typename T::value_type;
            if constexpr (std::is_trivially_copyable_v<E> &&
                          !std::is_same_v<E, bool>)
              {
                const std::uint64_t n = length(sizeof(E));
                x.resize(n);
                raw(x.data(), n * sizeof(E));
              }
            else
              {
                const std::uint64_t n = length(1);
                x.clear();
                x.reserve(n);
                for (std::uint64_t k = 0; k < n; ++k)
                  {
                    E e{};
                    load(e);
                    x.push_back(e);
                  }
              }
          }
        else if constexpr (std::is_same_v<T, std::string>)
          {
            const std::uint64_t n = length(1);
            x.resize(n);
            raw(x.data(), n);
          }
        else if constexpr (is_unordered_map<T>::value)
          {
            const std::uint64_t n = length(1);
            x.clear();
            for (std::uint64_t k = 0; k < n; ++k)
              {
                typename T::key_type    key{};
                typename T::mapped_type value{};
                load(key);
                load(value);
                x.emplace(key, value);
              }
          }
        else if constexpr (std::is_trivially_copyable_v<T>)
          raw(&x, sizeof(T));
        else
          x.serialize(*this);
      }
    };
  } // namespace Checkpoint
} // namespace shatter

#endif
