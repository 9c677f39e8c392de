/**
 * @file
 * The neighbour subsystem, one for the particles' Verlet
 * lists and the contact's broad phase:
 *  - Grid: a uniform grid of cubic cells, a point's cell and the cells'
 *    Morton keys;
 *  - CellTable: the occupied cells of a grid from items sorted by their
 *    cell's key (each cell a contiguous range of the items), and the cell
 *    of a key in O(1) (open addressing);
 *  - Moves and Skin: how far the items moved since the lists were built,
 *    and the rebuild test (a pair's distance changes by at most twice the
 *    largest move: the lists stay complete while that is within the skin);
 *  - NodeRecords and RecordedNodes: what the node pass writes for a
 *    neighbour list over nodes (their packed positions and velocities in
 *    the list's order, and their moves since its build), so that the node
 *    pass knows a list's records, not the particle system.
 */
#ifndef shatter_base_neighbours_h
#define shatter_base_neighbours_h

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace shatter
{
  namespace Neighbours
  {
    /** A uniform grid of cubic cells of side h. */
    class Grid
    {
    public:
      explicit Grid(const double h = 1)
        : h(h)
        , inv(1 / h)
      {}

      double
      cell_size() const
      {
        return h;
      }

      /** The integer coordinates of the cell of @p x. */
      void
      cell(const double *x, long (&c)[3]) const
      {
        for (unsigned int d = 0; d < 3; ++d)
          c[d] = long(std::floor(x[d] * inv));
      }

      /** Morton key of cell (i, j, k): 21 bits per coordinate, offset by
       *  2^20 (cells further out alias: a lookup then finds extra items,
       *  which the callers' distance tests reject). */
      static std::uint64_t
      key(const long i, const long j, const long k)
      {
        const std::uint64_t o = 1ULL << 20;
        return spread(std::uint64_t(i + o)) << 2 |
               spread(std::uint64_t(j + o)) << 1 | spread(std::uint64_t(k + o));
      }

      /** The key of the cell of @p x. */
      std::uint64_t
      key_of(const double *x) const
      {
        long c[3];
        cell(x, c);
        return key(c[0], c[1], c[2]);
      }

    private:
      double h, inv;

      /** Spread the low 21 bits of v to every third bit. */
      static std::uint64_t
      spread(std::uint64_t v)
      {
        v &= 0x1FFFFF;
        v = (v | v << 32) & 0x1F00000000FFFFULL;
        v = (v | v << 16) & 0x1F0000FF0000FFULL;
        v = (v | v << 8) & 0x100F00F00F00F00FULL;
        v = (v | v << 4) & 0x10C30C30C30C30C3ULL;
        v = (v | v << 2) & 0x1249249249249249ULL;
        return v;
      }
    };

    /**
     * The occupied cells of a grid: built from the keys of items sorted by
     * key (consecutive equal keys form one cell, the cells in the items'
     * order), each cell the item range [begin(c), end(c)); find() gives the
     * cell of a key.  The storage is kept between builds (no allocation
     * per build).
     */
    class CellTable
    {
    public:
      /** From @p n items whose keys @p key_at(q) are sorted. */
      template <class KeyAt>
      void
      build(const unsigned int n, const KeyAt &key_at)
      {
        keys.clear();
        first.clear();
        cell_of_item.resize(n);
        for (unsigned int q = 0; q < n; ++q)
          {
            if (q == 0 || key_at(q) != key_at(q - 1))
              {
                keys.push_back(key_at(q));
                first.push_back(q);
              }
            cell_of_item[q] = first.size() - 1;
          }
        const unsigned int n_cells = first.size();
        first.push_back(n);
        std::size_t size = 16;
        while (size < 2 * n_cells)
          size *= 2;
        table.assign(size, ~0u);
        mask = size - 1;
        for (unsigned int c = 0; c < n_cells; ++c)
          {
            std::size_t h = hash(keys[c]);
            while (table[h] != ~0u)
              h = (h + 1) & mask;
            table[h] = c;
          }
      }

      unsigned int
      n_cells() const
      {
        return keys.size();
      }
      /** The cell of @p key, or ~0u if no item is in it. */
      unsigned int
      find(const std::uint64_t key) const
      {
        for (std::size_t h = hash(key); table[h] != ~0u; h = (h + 1) & mask)
          if (keys[table[h]] == key)
            return table[h];
        return ~0u;
      }
      /** The items of cell @p c. */
      unsigned int
      begin(const unsigned int c) const
      {
        return first[c];
      }
      unsigned int
      end(const unsigned int c) const
      {
        return first[c + 1];
      }
      /** The cell of item @p q. */
      unsigned int
      cell_of(const unsigned int q) const
      {
        return cell_of_item[q];
      }

    private:
      std::vector<std::uint64_t> keys;
      std::vector<unsigned int>  first, cell_of_item, table;
      std::size_t                mask = 0;

      std::size_t
      hash(const std::uint64_t key) const
      {
        return std::size_t((key * 0x9E3779B97F4A7C15ULL) >> 20) & mask;
      }
    };

    /**
     * The moves since the last list build, for the rebuild test: the
     * largest (squared) and their bounding box (maxima and minima: the
     * same for any chunking and thread count).
     */
    struct Moves
    {
      static constexpr double big  = std::numeric_limits<double>::max();
      double                  max2 = 0;
      double lo[3] = {big, big, big}, hi[3] = {-big, -big, -big};
      /** Add the move from @p xb to @p x. */
      void
      add(const double *x, const double *xb)
      {
        double m2 = 0;
        for (unsigned int d = 0; d < 3; ++d)
          {
            const double dd = x[d] - xb[d];
            m2 += dd * dd;
            lo[d] = std::min(lo[d], dd);
            hi[d] = std::max(hi[d], dd);
          }
        max2 = std::max(max2, m2);
      }
      void
      merge(const Moves &o)
      {
        max2 = std::max(max2, o.max2);
        for (unsigned int d = 0; d < 3; ++d)
          {
            lo[d] = std::min(lo[d], o.lo[d]);
            hi[d] = std::max(hi[d], o.hi[d]);
          }
      }
      /**
       * A pair's distance changes by at most |u_i - u_j| <= 2 max_i
       * |u_i - c| for the moves u and any vector c: the lists are as
       * good as new after a common translation.  With c the centre of
       * the moves' bounding box, max |u_i - c|^2 <= sum_d (half its
       * extent)^2; the smaller of that and max |u_i|^2 is the criterion
       * (a debris cloud or a falling body that moves as a whole keeps
       * its lists).
       */
      double
      bound2() const
      {
        double box2 = 0;
        for (unsigned int d = 0; d < 3; ++d)
          box2 += 0.25 * (hi[d] - lo[d]) * (hi[d] - lo[d]);
        return std::min(max2, box2);
      }
    };

    /**
     * The skin of a neighbour list: pairs within cutoff + skin are listed,
     * so the list stays complete while no pair's distance has changed by
     * more than the skin, i.e. while twice the largest move is within it.
     */
    struct Skin
    {
      /** The skin [m]. */
      double length = 0;
      /** Whether a move of at most @p move [m] since the build may have
       *  brought an unlisted pair within the cutoff. */
      bool
      expired(const double move) const
      {
        return 2 * move > length;
      }
      /** The same for a squared move @p move2 [m^2]. */
      bool
      expired_squared(const double move2) const
      {
        return 4 * move2 > length * length;
      }
    };

    /**
     * What the node pass writes for a neighbour list over nodes: per node
     * its slot in the list's order (~0u: not in the list), where the slot's
     * position and velocity go in the packed records (xv + 8 slot: x, y, z,
     * vx, vy, vz), and per node the position at the last list build (3
     * values).
     */
    struct NodeRecords
    {
      const unsigned int *slot;
      double             *xv;
      const double       *x_build;
    };

    /** A neighbour list over nodes whose records the node pass writes
     *  (the particles' pair lists). */
    class RecordedNodes
    {
    public:
      virtual ~RecordedNodes() = default;
      /** Whether the node pass is to write the records now (between a
       *  list build and the next change of the list's items). */
      virtual bool
      owns_node_update() const = 0;
      /** Where to write them, for @p n_nodes nodes. */
      virtual NodeRecords
      node_records(const unsigned int n_nodes) = 0;
      /** The node pass wrote them: the moves since the last build. */
      virtual void
      nodes_recorded(const Moves &moves) = 0;
    };
  } // namespace Neighbours
} // namespace shatter

#endif
