#include <deal.II/base/parallel.h>

#include <shatter/base/parallel.h>
#include <shatter/base/simd.h>
#include <shatter/particles/particles.h>

#include <tbb/parallel_sort.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <type_traits>

using namespace dealii;

namespace shatter
{
  namespace Particles
  {
    namespace
    {
      /** (s2)^(gamma/2) with a fast path for even integer gamma. */
      struct Power
      {
        double       gamma;
        unsigned int half = 0; ///< gamma/2 if an integer <= 32

        explicit Power(const double g)
          : gamma(g)
        {
          const double h = g / 2;
          if (h == std::floor(h) && h >= 1 && h <= 32)
            half = static_cast<unsigned int>(h);
        }

        inline double
        operator()(const double s2) const
        {
          if (half == 0)
            return std::pow(s2, 0.5 * gamma);
          double r = 1, b = s2;
          for (unsigned int e = half; e > 0; e >>= 1)
            {
              if (e & 1)
                r *= b;
              b *= b;
            }
          return r;
        }
      };

      /** s2^Half for a compile-time Half >= 1 (doubles or batches). */
      template <unsigned int Half, typename T>
      DEAL_II_ALWAYS_INLINE inline T
      power_of(const T s2)
      {
        T r = s2, b = s2;
        for (unsigned int e = Half >> 1, first = Half & 1; e > 0; e >>= 1)
          {
            b *= b;
            if (e & 1)
              {
                r     = first ? r * b : b;
                first = 1;
              }
          }
        return r;
      }

      /** c[i][l] = r[l][i]: 8 x 8 doubles in three shuffle stages. */
      DEAL_II_ALWAYS_INLINE inline void
      transpose(const Simd::Batch (&r)[8], Simd::Batch (&c)[8])
      {
        static_assert(Simd::width == 8, "the transpose is 8 x 8");
        using M = Simd::Mask;
        Simd::Batch t[8], u[8];
        for (unsigned int i = 0; i < 4; ++i)
          {
            t[2 * i]     = __builtin_shuffle(r[2 * i],
                                         r[2 * i + 1],
                                         M{0, 8, 2, 10, 4, 12, 6, 14});
            t[2 * i + 1] = __builtin_shuffle(r[2 * i],
                                             r[2 * i + 1],
                                             M{1, 9, 3, 11, 5, 13, 7, 15});
          }
        for (unsigned int h = 0; h < 2; ++h)
          for (unsigned int i = 0; i < 2; ++i)
            {
              // Rows 4h..4h+3: components i, i+4 and i+2, i+6.
              u[4 * h + i] = __builtin_shuffle(t[4 * h + i],
                                               t[4 * h + i + 2],
                                               M{0, 1, 8, 9, 4, 5, 12, 13});
              u[4 * h + i + 2] =
                __builtin_shuffle(t[4 * h + i],
                                  t[4 * h + i + 2],
                                  M{2, 3, 10, 11, 6, 7, 14, 15});
            }
        // u[m] (m < 4) holds component m of rows 0..3 in its low half and
        // m + 4 in its high half; u[m + 4] the same for rows 4..7.
        for (unsigned int m = 0; m < 4; ++m)
          {
            c[m] =
              __builtin_shuffle(u[m], u[m + 4], M{0, 1, 2, 3, 8, 9, 10, 11});
            c[m + 4] =
              __builtin_shuffle(u[m], u[m + 4], M{4, 5, 6, 7, 12, 13, 14, 15});
          }
      }

      struct Partial
      {
        double potential = 0, created = 0, omega2 = 0, neighbours = 0;
        double dissipation = 0;
        /** max over the listed pairs of (normal relative speed / sigma)^2. */
        double closing2 = 0;
        void
        merge(const Partial &o)
        {
          potential += o.potential;
          created += o.created;
          omega2 = std::max(omega2, o.omega2);
          neighbours += o.neighbours;
          dissipation += o.dissipation;
          closing2 = std::max(closing2, o.closing2);
        }
      };
    } // namespace

    ParticleSystem::ParticleSystem(const ParticleParameters  &params,
                                   const State::State        &state,
                                   const std::vector<double> &bulk_modulus)
      : params(params)
    {
      const auto &nodes = state.nodes;
      node_bulk.resize(nodes.n);
      for (unsigned int i = 0; i < nodes.n; ++i)
        node_bulk[i] = bulk_modulus[nodes.body[i]];
      particle.assign(nodes.n, 0);
    }

    unsigned int
    ParticleSystem::update(const State::State &state, const bool relax_births)
    {
      const auto &nodes = state.nodes;
      const auto &el    = state.elements;
      if (el.failed.empty())
        return 0;
      std::fill(fresh.begin(), fresh.end(), 0);
      relax_fresh        = relax_births;
      unsigned int n_new = 0;
      for (unsigned int i = 0; i < nodes.n; ++i)
        {
          if (particle[i])
            continue;
          const unsigned int b = nodes.slot_offset[i],
                             e = nodes.slot_offset[i + 1];
          if (b == e)
            continue;
          bool all_failed = true;
          for (unsigned int s = b; s < e && all_failed; ++s)
            all_failed = el.failed[nodes.slots[s] / 4] != 0;
          if (!all_failed)
            continue;
          // The hydrostatic pressure its failed elements hand to it
          // (volume-weighted), and their mean damage.
          // Their internal energy and temperature, frozen when they failed.
          double w = 0, p = 0, phi = 0, u = 0, T = 0;
          for (unsigned int s = b; s < e; ++s)
            {
              const unsigned int k  = nodes.slots[s] / 4;
              const double       wk = el.volume0[k];
              const double      *st = &el.stress[6 * k];
              w += wk;
              p += wk * (el.pressure.empty() ? -(st[0] + st[1] + st[2]) / 3 :
                                               el.pressure[k]);
              phi += wk * (el.damage.empty() ? 1. : el.damage[k]);
              u += wk * (el.energy.empty() ? 0. : el.energy[k]);
              T += wk * (el.temperature.empty() ? 0. : el.temperature[k]);
            }
          particle[i] = 1;
          node.push_back(i);
          // The node's share of the reference volume (not mass / rho:
          // mass scaling adds mass, not volume).
          const double V = nodes.lumped_volume[i];
          volume.push_back(V);
          radius.push_back(std::cbrt(3 * V / (4 * M_PI)));
          // Interaction radius: no pair of neighbours starts inside the
          // cutoff, so a new particle stores no potential energy (mesh
          // nodes are closer than two radii, by up to 10x on graded or
          // sliver-cleaned meshes; overlapping soft spheres would explode).
          double d2_min = std::numeric_limits<double>::max();
          for (unsigned int s = b; s < e; ++s)
            for (const unsigned int j : el.nodes[nodes.slots[s] / 4])
              if (j != i)
                {
                  double d2 = 0;
                  for (unsigned int d = 0; d < 3; ++d)
                    {
                      const double dx = nodes.x[3 * i + d] - nodes.x[3 * j + d];
                      d2 += dx * dx;
                    }
                  d2_min = std::min(d2_min, d2);
                }
          // (Bodies that start as particles keep their radii: the user
          // placed them.)
          reach.push_back(
            relax_births ?
              std::min(radius.back(), std::sqrt(d2_min) / params.cutoff_ratio) :
              radius.back());
          pressure.push_back(p / w);
          damage.push_back(phi / w);
          heat.push_back(u / w);
          temperature.push_back(T / w);
          bulk.push_back(node_bulk[i]);
          mass.push_back(nodes.mass[i]);
          inv_mass.push_back(1 / nodes.mass[i]);
          fresh.push_back(1);
          ++n_new;
        }
      if (n_new > 0)
        {
          build_needed   = true;
          fresh_in_slots = true;
          double d       = 0;
          for (const auto r : reach)
            d += 2 * r;
          skin.length = params.skin * d / reach.size();
        }
      return n_new;
    }

    void
    ParticleSystem::build_lists(const State::State &state)
    {
      ++builds;
      build_needed      = false;
      pressure_in_slots = -1; // the slots' pressures are copied anew
      fresh_in_slots    = true;
      double r_max      = 0;
      for (const auto r : reach)
        r_max = std::max(r_max, r);
      // Cells as large as the longest listed pair: its partner is in one
      // of the 27 cells around.
      const Neighbours::Grid grid(params.cutoff_ratio * r_max + skin.length);
      sort_slots(state, grid);
      const unsigned int n_chunks = list_rows(grid);
      assemble_lists(n_chunks);
      pair_lengths();
    }

    void
    ParticleSystem::sort_slots(const State::State     &state,
                               const Neighbours::Grid &grid)
    {
      const unsigned int n = node.size();
      const double      *X = state.nodes.x.data();
      // Slots: the particles sorted by the Morton key of their cell (the
      // keys in the last build's slot order, which is nearly sorted; the
      // pairs (key, particle) are distinct, so the order is unique).
      const bool had_slots = order.size() == n;
      keyed.resize(n);
      dealii::parallel::apply_to_subranges(
        0u,
        n,
        [&](const unsigned int b, const unsigned int e) {
          for (unsigned int q = b; q < e; ++q)
            {
              const unsigned int k = had_slots ? order[q] : q;
              keyed[q]             = {grid.key_of(X + 3 * node[k]), k};
            }
        },
        4096);
      if (!std::is_sorted(keyed.begin(), keyed.end()))
        tbb::parallel_sort(keyed.begin(), keyed.end());
      order.resize(n);
      slot_of.resize(n);
      slot_node.resize(n);
      s_reach.resize(n);
      s_bulk.resize(n);
      s_inv_mass.resize(n);
      s_mass.resize(n);
      s_pressure.resize(n);
      s_volume.resize(n);
      s_fresh.resize(n);
      dealii::parallel::apply_to_subranges(
        0u,
        n,
        [&](const unsigned int b, const unsigned int e) {
          for (unsigned int q = b; q < e; ++q)
            {
              const unsigned int k = keyed[q].second;
              order[q]             = k;
              slot_of[k]           = q;
              slot_node[q]         = node[k];
              s_reach[q]           = reach[k];
              s_bulk[q]            = bulk[k];
              s_inv_mass[q]        = inv_mass[k];
              s_mass[q]            = mass[k];
              s_pressure[q]        = std::max(pressure[k], 0.);
              s_volume[q]          = volume[k];
              s_fresh[q]           = fresh[k];
            }
        },
        4096);
      x_build.clear();      // no move to measure against the new slots
      slot_of_node.clear(); // the node pass's map, derived anew
      pack(state);
      x_build.resize(3 * n);
      for (unsigned int q = 0; q < n; ++q)
        for (unsigned int d = 0; d < 3; ++d)
          x_build[3 * q + d] = xv[8 * q + d];
      // Chunks of about n / 16 slots, 256 to 4096: enough chunks for the
      // threads, and most pairs inside one (about 90 % at 4096 slots of a
      // lattice).
      pair_chunk = std::clamp((n + 15) / 16, 256u, 4096u);

      // The occupied cells in slot order (each a contiguous slot range).
      cells.build(n, [&](const unsigned int q) { return keyed[q].first; });
    }

    unsigned int
    ParticleSystem::list_rows(const Neighbours::Grid &grid)
    {
      const unsigned int n = node.size();
      // The lists, chunk by chunk in parallel: each chunk scans the 27
      // cells around each of its cells once (consecutive slots share their
      // cell) and keeps its rows in its own buffer.  The occupied cells
      // around are visited in ascending slot ranges, so every row comes out
      // in ascending slots (deterministic, and the pair loop walks memory
      // forwards) with no sort.
      const unsigned int n_chunks = (n + pair_chunk - 1) / pair_chunk;
      chunk_entries.resize(n_chunks);
      row_half.resize(n);
      row_cross.resize(n);
      row_half_skin.resize(n);
      row_cross_skin.resize(n);
      const double rc = params.cutoff_ratio;
      dealii::parallel::apply_to_subranges(
        0u,
        n_chunks,
        [&](const unsigned int c_begin, const unsigned int c_end) {
          using B                     = Simd::Batch;
          constexpr unsigned int    W = Simd::width;
          std::vector<unsigned int> cross, half_skin, cross_skin, cand_slot;
          std::vector<double>       cand; // x, y, z, reach: 4 rows of stride
          B                         lane_index;
          for (unsigned int l = 0; l < W; ++l)
            lane_index[l] = l;
          for (unsigned int c = c_begin; c < c_end; ++c)
            {
              const unsigned int b = c * pair_chunk,
                                 e = std::min(n, b + pair_chunk);
              auto &out            = chunk_entries[c];
              out.clear();
              out.reserve(16 * (e - b));
              unsigned int last_cell = ~0u, n_cand = 0, stride = 0;
              for (unsigned int k = b; k < e; ++k)
                {
                  if (cells.cell_of(k) != last_cell)
                    {
                      // The candidates of this cell's particles: the
                      // slots of the occupied cells around, in ascending
                      // order (each cell a contiguous range; the ranges
                      // sorted by their first slot), gathered once per
                      // cell into rows of positions and radii.
                      last_cell = cells.cell_of(k);
                      long cc[3];
                      grid.cell(&xv[8 * k], cc);
                      unsigned int range[27][2], n_ranges = 0;
                      for (long i = -1; i <= 1; ++i)
                        for (long j = -1; j <= 1; ++j)
                          for (long l = -1; l <= 1; ++l)
                            {
                              const unsigned int m =
                                cells.find(Neighbours::Grid::key(cc[0] + i,
                                                                 cc[1] + j,
                                                                 cc[2] + l));
                              if (m == ~0u)
                                continue;
                              unsigned int p = n_ranges++;
                              for (; p > 0 && range[p - 1][0] > cells.begin(m);
                                   --p)
                                {
                                  range[p][0] = range[p - 1][0];
                                  range[p][1] = range[p - 1][1];
                                }
                              range[p][0] = cells.begin(m);
                              range[p][1] = cells.end(m);
                            }
                      n_cand = 0;
                      for (unsigned int r = 0; r < n_ranges; ++r)
                        n_cand += range[r][1] - range[r][0];
                      stride = (n_cand + W - 1) / W * W;
                      if (cand.size() < 4 * stride)
                        cand.resize(4 * stride);
                      if (cand_slot.size() < stride)
                        cand_slot.resize(stride);
                      unsigned int q = 0;
                      for (unsigned int r = 0; r < n_ranges; ++r)
                        for (unsigned int j = range[r][0]; j < range[r][1];
                             ++j, ++q)
                          {
                            cand[q]              = xv[8 * j];
                            cand[stride + q]     = xv[8 * j + 1];
                            cand[2 * stride + q] = xv[8 * j + 2];
                            cand[3 * stride + q] = xv[8 * j + 7];
                            cand_slot[q]         = j;
                          }
                      for (; q < stride; ++q)
                        {
                          for (unsigned int d = 0; d < 4; ++d)
                            cand[d * stride + q] = 0;
                          cand_slot[q] = k;
                        }
                    }
                  cross.clear();
                  const double     *xk  = &xv[8 * k];
                  const std::size_t row = out.size();
                  // Eight candidates at a time; in-chunk pairs once (only
                  // with later slots).  A row is [in-chunk pairs within
                  // the cutoff, other pairs within the cutoff, in-chunk
                  // pairs in the skin, other pairs in the skin], each part
                  // in ascending slots: the pair loop skips its batches
                  // of the skin with no pair inside the cutoff.
                  half_skin.clear();
                  cross_skin.clear();
                  for (unsigned int q0 = 0; q0 < n_cand; q0 += W)
                    {
                      B cx, cy, cz, cr;
                      std::memcpy(&cx, &cand[q0], sizeof(B));
                      std::memcpy(&cy, &cand[stride + q0], sizeof(B));
                      std::memcpy(&cz, &cand[2 * stride + q0], sizeof(B));
                      std::memcpy(&cr, &cand[3 * stride + q0], sizeof(B));
                      const B dx = xk[0] - cx, dy = xk[1] - cy, dz = xk[2] - cz;
                      const B r2   = dx * dx + dy * dy + dz * dz;
                      const B rcut = rc * 0.5 * (xk[7] + cr);
                      const B rl   = rcut + skin.length;
                      const auto hit =
                        (r2 < rl * rl) & (lane_index < double(n_cand - q0));
                      const unsigned int near = Simd::bits(r2 < rcut * rcut);
                      unsigned int       bits = Simd::bits(hit);
                      for (; bits != 0; bits &= bits - 1)
                        {
                          const unsigned int l      = __builtin_ctz(bits);
                          const unsigned int j      = cand_slot[q0 + l];
                          const bool         inside = j >= b && j < e;
                          if (inside && j <= k)
                            continue;
                          if (near >> l & 1)
                            (inside ? out : cross).push_back(j);
                          else
                            (inside ? half_skin : cross_skin).push_back(j);
                        }
                    }
                  row_half[k]       = out.size() - row;
                  row_cross[k]      = cross.size();
                  row_half_skin[k]  = half_skin.size();
                  row_cross_skin[k] = cross_skin.size();
                  out.insert(out.end(), cross.begin(), cross.end());
                  out.insert(out.end(), half_skin.begin(), half_skin.end());
                  out.insert(out.end(), cross_skin.begin(), cross_skin.end());
                }
            }
        },
        1);
      return n_chunks;
    }

    void
    ParticleSystem::assemble_lists(const unsigned int n_chunks)
    {
      const unsigned int n = node.size();
      list_offset.resize(n + 1);
      list_split.resize(3 * n);
      list_offset[0] = 0;
      for (unsigned int k = 0; k < n; ++k)
        {
          list_split[3 * k]     = list_offset[k] + row_half[k];
          list_split[3 * k + 1] = list_split[3 * k] + row_cross[k];
          list_split[3 * k + 2] = list_split[3 * k + 1] + row_half_skin[k];
          list_offset[k + 1]    = list_split[3 * k + 2] + row_cross_skin[k];
        }
      // W padding entries: the pair loop reads whole batches of a row.
      list.resize(list_offset[n] + Simd::width);
      std::fill(list.end() - Simd::width, list.end(), 0u);
      dealii::parallel::apply_to_subranges(
        0u,
        n_chunks,
        [&](const unsigned int c_begin, const unsigned int c_end) {
          for (unsigned int c = c_begin; c < c_end; ++c)
            {
              std::copy(chunk_entries[c].begin(),
                        chunk_entries[c].end(),
                        list.begin() + list_offset[c * pair_chunk]);
            }
        },
        1);
    }

    void
    ParticleSystem::pair_lengths()
    {
      const unsigned int n  = node.size();
      const double       rc = params.cutoff_ratio;
      // The length of each pair: the mean interaction radius, or the
      // pair's own (smaller) length when it was born overlapping
      // (pair_sigma; the pair loop reads list_sigma only while there are
      // such pairs).
      auto pair_key = [&](const unsigned int a, const unsigned int b) {
        const unsigned int pa = order[a], pb = order[b];
        return (std::uint64_t(std::min(pa, pb)) << 32) | std::max(pa, pb);
      };
      auto distance = [&](const unsigned int k, const unsigned int j) {
        double d2 = 0;
        for (unsigned int e = 0; e < 3; ++e)
          {
            const double d = xv[8 * k + e] - xv[8 * j + e];
            d2 += d * d;
          }
        return std::sqrt(d2);
      };
      auto sigma_of = [&](const unsigned int k, const unsigned int j) {
        if (!pair_sigma.empty())
          {
            const auto it = pair_sigma.find(pair_key(k, j));
            if (it != pair_sigma.end())
              return it->second;
          }
        return 0.5 * (s_reach[k] + s_reach[j]);
      };
      // A particle born within the cutoff of another (a node that sat on a
      // fragment's surface next to a particle, two sides of a closed
      // crack): the pair starts at its cutoff, so the birth stores no
      // energy (theory section 9).  Every entry of the pair changes.
      if (relax_fresh &&
          std::find(s_fresh.begin(), s_fresh.end(), 1) != s_fresh.end())
        for (unsigned int k = 0; k < n; ++k)
          for (unsigned int q = list_offset[k]; q < list_offset[k + 1]; ++q)
            {
              const unsigned int j = list[q];
              if (!(s_fresh[k] || s_fresh[j]))
                continue;
              const double d = distance(k, j);
              if (d < rc * sigma_of(k, j))
                pair_sigma[pair_key(k, j)] = d / rc;
            }
      // Forget the pairs that have separated beyond their normal cutoff
      // (neither potential acts there, so nothing jumps).
      for (auto it = pair_sigma.begin(); it != pair_sigma.end();)
        {
          const unsigned int k = slot_of[it->first >> 32],
                             j = slot_of[it->first & 0xffffffffu];
          if (distance(k, j) > rc * 0.5 * (s_reach[k] + s_reach[j]))
            it = pair_sigma.erase(it);
          else
            ++it;
        }
      if (pair_sigma.empty())
        list_sigma.clear();
      else
        {
          list_sigma.resize(list.size());
          std::fill(list_sigma.end() - Simd::width, list_sigma.end(), 1.);
          dealii::parallel::apply_to_subranges(
            0u,
            n,
            [&](const unsigned int b, const unsigned int e) {
              for (unsigned int k = b; k < e; ++k)
                for (unsigned int q = list_offset[k]; q < list_offset[k + 1];
                     ++q)
                  list_sigma[q] = sigma_of(k, list[q]);
            },
            1024);
        }
    }

    void
    ParticleSystem::align_xv()
    {
      const unsigned int n = order.size();
      // A batch of padding records (the list build reads whole batches of
      // consecutive slots), and the alignment.
      if (xv_storage.size() != 8 * (n + Simd::width) + 8)
        xv_storage.assign(8 * (n + Simd::width) + 8, 0.);
      const auto misalignment =
        reinterpret_cast<std::uintptr_t>(xv_storage.data()) % 64;
      xv =
        xv_storage.data() + (misalignment == 0 ? 0 : (64 - misalignment) / 8);
    }

    void
    ParticleSystem::pack(const State::State &state)
    {
      const unsigned int n = order.size();
      align_xv();
      const double *x = state.nodes.x.data(), *v = state.nodes.v.data();
      // With the moves since the last build, for the rebuild criterion.
      std::vector<Moves> partials;
      const bool         built = x_build.size() == 3 * n;
      const Moves        move  = Parallel::chunked_reduce(
        0u,
        n,
        [&](const unsigned int b, const unsigned int e, Moves &result) {
          Moves r; // in registers, not reloaded per slot
          for (unsigned int q = b; q < e; ++q)
            {
              double       *p  = xv + 8 * q;
              const double *xn = x + 3 * slot_node[q],
                           *vn = v + 3 * slot_node[q];
              p[0]             = xn[0];
              p[1]             = xn[1];
              p[2]             = xn[2];
              p[3]             = vn[0];
              p[4]             = vn[1];
              p[5]             = vn[2];
              p[6]             = s_bulk[q];
              p[7]             = s_reach[q];
              if (built)
                r.add(p, &x_build[3 * q]);
            }
          result = r;
        },
        partials);
      max_move2 = built && n > 0 ? move.bound2() : 0;
      xv_shift  = xv - xv_storage.data();
    }

    Neighbours::NodeRecords
    ParticleSystem::node_records(const unsigned int n_nodes)
    {
      Assert(owns_node_update(), ExcInternalError());
      align_xv(); // (the records where the last pack() put them)
      if (slot_of_node.size() != n_nodes)
        {
          // Derived from the slots (not in checkpoints): per node, its
          // slot and its position at the last build.
          slot_of_node.assign(n_nodes, ~0u);
          x_build_node.assign(3 * n_nodes, 0.);
          for (unsigned int q = 0; q < order.size(); ++q)
            {
              slot_of_node[slot_node[q]] = q;
              for (unsigned int d = 0; d < 3; ++d)
                x_build_node[3 * slot_node[q] + d] = x_build[3 * q + d];
            }
        }
      return Neighbours::NodeRecords{slot_of_node.data(),
                                     xv,
                                     x_build_node.data()};
    }

    void
    ParticleSystem::nodes_recorded(const Moves &moves)
    {
      max_move2  = moves.bound2();
      xv_current = true;
    }

    ParticleResult
    ParticleSystem::compute(State::State &state, const double dt)
    {
      const unsigned int n = node.size();
      if (n == 0)
        return ParticleResult();
      damping_force.resize(3 * n, 0.);
      bool rebuild = build_needed || order.size() != n;
      if (!rebuild)
        {
          // Positions and velocities gathered in slot order (locality in
          // the pair loop), unless the node pass wrote them; a list build
          // when the particles moved half the skin relative to a common
          // translation.  (xv is re-pointed into this object's storage: a
          // copy of the system keeps the records only where the copy's
          // alignment put them in the same place.)
          if (xv_current)
            {
              align_xv();
              xv_current = std::size_t(xv - xv_storage.data()) == xv_shift;
            }
          if (!xv_current)
            pack(state);
          rebuild = skin.expired_squared(max_move2);
        }
      if (rebuild)
        {
          const auto start = std::chrono::steady_clock::now();
          build_lists(state);
          build_seconds += std::chrono::duration<double>(
                             std::chrono::steady_clock::now() - start)
                             .count();
        }
      // Scratch of the pair loop (not in checkpoints).
      chunk_force.resize(3 * n);
      chunk_damping.resize(3 * n);
      chunk_stiffness.resize(n);
      chunk_viscosity.resize(n);
      xv_current = false; // consumed
      const Power power(params.exponent);
      return power.half == 6 ? pair_forces<6>(state, dt) :
                               pair_forces<0>(state, dt);
    }

    namespace
    {
      /**
       * What the pair pass reads and writes: the potential's constants
       * and the packed arrays (the functions below take them into local
       * restrict-qualified pointers, as the compiler ignores restrict on
       * members).  A neighbour j is one cache line: X + 8 j (position),
       * V + 8 j (velocity), K[8 j] (bulk modulus), R8[8 j] (interaction
       * radius).
       */
      struct PairPass
      {
        unsigned int n = 0, pair_chunk = 1;
        double gamma = 0, rc = 0, uc = 0, rc2 = 0, inv_rc = 0, alpha_factor = 0;
        double damping = 0, stiffness = 0;
        bool   any_pressure = false, any_fresh = false, mean_sigma = true;
        const double *X = nullptr, *V = nullptr, *K = nullptr, *R8 = nullptr;
        const double *IM = nullptr, *M = nullptr, *P = nullptr, *R = nullptr,
                     *Vol              = nullptr;
        const double       *S          = nullptr;
        const std::uint8_t *fresh_slot = nullptr;
        const unsigned int *L = nullptr, *list_offset = nullptr,
                           *list_split = nullptr;
        const unsigned int *slot_node = nullptr, *order = nullptr;
        /** The chunk arrays: pair forces, damping forces, stiffness and
         *  viscosity sums per slot. */
        double *F = nullptr, *FD = nullptr, *KS = nullptr, *CS = nullptr;
        double *damping_force = nullptr;
        /** The nodes' forces. */
        double *force = nullptr;
      };

      /** A chunk's sums over its lanes. */
      struct ChunkSums
      {
        Simd::Batch closing2 = Simd::Batch{}, potential = Simd::Batch{},
                    created = Simd::Batch{}, neighbours = Simd::Batch{};
      };

      /** The pressure potential's coefficients of the lanes' pairs
       *  (eqs. 10-11 made symmetric): c = (p_i r_i V_j + p_j r_j V_i)/2
       *  with the compressive pressures. */
      DEAL_II_ALWAYS_INLINE inline Simd::Batch
      pressure_coefficients(const PairPass    &p,
                            const unsigned int k,
                            const unsigned int (&jj)[Simd::width])
      {
        const double *DEAL_II_RESTRICT P   = p.P;
        const double *DEAL_II_RESTRICT R   = p.R;
        const double *DEAL_II_RESTRICT Vol = p.Vol;
        Simd::Batch                    cp;
        for (unsigned int l = 0; l < Simd::width; ++l)
          {
            const unsigned int j = jj[l];
            cp[l] = 0.5 * (P[k] * R[k] * Vol[j] + P[j] * R[j] * Vol[k]);
          }
        return cp;
      }

      /** The opposite forces on the in-chunk neighbours within the cutoff
       *  (the lanes in @p bits), lane by lane: the lanes as bits, visited
       *  lowest first (a branch per lane would be mispredicted half the
       *  time). */
      DEAL_II_ALWAYS_INLINE inline void
      scatter_opposite(const PairPass &p,
                       unsigned int    bits,
                       const unsigned int (&jj)[Simd::width],
                       const Simd::Batch (&fj)[3],
                       const Simd::Batch &k2w,
                       const Simd::Batch (&fdj)[3],
                       const Simd::Batch &cdw)
      {
        double *DEAL_II_RESTRICT F  = p.F;
        double *DEAL_II_RESTRICT FD = p.FD;
        double *DEAL_II_RESTRICT KS = p.KS;
        double *DEAL_II_RESTRICT CS = p.CS;
        for (; bits != 0; bits &= bits - 1)
          {
            const unsigned int l  = __builtin_ctz(bits);
            double            *Fj = F + 3 * jj[l];
            KS[jj[l]] += k2w[l];
            Fj[0] -= fj[0][l];
            Fj[1] -= fj[1][l];
            Fj[2] -= fj[2][l];
            if (p.damping > 0)
              {
                double *FDj = FD + 3 * jj[l];
                CS[jj[l]] += cdw[l];
                FDj[0] -= fdj[0][l];
                FDj[1] -= fdj[1][l];
                FDj[2] -= fdj[2][l];
              }
          }
      }

      /**
       * The pairs of row (slot) @p k of a chunk ending at @p e, eight list
       * entries at a time (SIMD lanes): the neighbours' records (one cache
       * line each) are loaded whole and transposed, so the lanes need no
       * gathers; every lane is computed and those outside the cutoff are
       * weighted out; a batch with none inside (the row's skin part: the
       * pairs that were outside the cutoff at the build) stops after the
       * motion limit.  In-chunk pairs (the parts of a row before
       * list_split[3 k] and from list_split[3 k + 1] to list_split[3 k + 2])
       * are listed once: the pair's energy and count are whole, and j gets
       * the opposite force; the other pairs are seen from both chunks, each
       * taking half the energy.  Inlined into the chunk loop (it is the hot
       * loop of the particles: measured in doc/benchmarks.md).
       */
      template <unsigned int Half>
      DEAL_II_ALWAYS_INLINE inline void
      row_pairs(const PairPass    &p,
                const unsigned int k,
                const unsigned int e,
                const Simd::Batch &lane_index,
                ChunkSums         &sums)
      {
        using B                                          = Simd::Batch;
        constexpr unsigned int               W           = Simd::width;
        const double *DEAL_II_RESTRICT       X           = p.X;
        const double *DEAL_II_RESTRICT       V           = p.V;
        const double *DEAL_II_RESTRICT       K           = p.K;
        const double *DEAL_II_RESTRICT       R8          = p.R8;
        const double *DEAL_II_RESTRICT       M           = p.M;
        const std::uint8_t *DEAL_II_RESTRICT fresh_slot  = p.fresh_slot;
        const unsigned int *DEAL_II_RESTRICT L           = p.L;
        const double *DEAL_II_RESTRICT       S           = p.S;
        double *DEAL_II_RESTRICT             F           = p.F;
        double *DEAL_II_RESTRICT             FD          = p.FD;
        double *DEAL_II_RESTRICT             KS          = p.KS;
        double *DEAL_II_RESTRICT             CS          = p.CS;
        const unsigned int                  *list_offset = p.list_offset,
                           *list_split                   = p.list_split;
        const double      *xk = X + 8 * k, *vk = V + 8 * k;
        const double       Kk      = K[8 * k];
        const unsigned int q_begin = list_offset[k], q_end = list_offset[k + 1];
        // The once-listed lanes: positions in the row in [0, h1)
        // and [s0, h2).
        const double h1 = list_split[3 * k] - q_begin,
                     s0 = list_split[3 * k + 1] - q_begin,
                     h2 = list_split[3 * k + 2] - q_begin;
        B fk[3] = {B{}, B{}, B{}}, fdk[3] = {B{}, B{}, B{}}, ksk = B{},
          csk = B{};
        // The neighbours' records of a later row on their way
        // into the cache (the loop waits on them otherwise).
        if (k + 2 < e)
          for (unsigned int q = list_offset[k + 2]; q < list_offset[k + 3]; ++q)
            {
              __builtin_prefetch(X + 8 * L[q]);
              __builtin_prefetch(F + 3 * L[q], 1);
            }
        for (unsigned int q0 = q_begin; q0 < q_end; q0 += W)
          {
            unsigned int jj[W];
            B            rec[W];
            for (unsigned int l = 0; l < W; ++l)
              {
                jj[l] = L[q0 + l];
                std::memcpy(&rec[l], X + 8 * jj[l], sizeof(B));
              }
            B c[8]; // x, y, z, vx, vy, vz, K, 1/m of the neighbours
            transpose(rec, c);
            B sigma;
            if (p.mean_sigma)
              sigma = 0.5 * (R8[8 * k] + c[7]);
            else
              std::memcpy(&sigma, S + q0, sizeof(B));
            // Lanes past the row read the next entries (the list
            // is padded): masked out, by selection (their r may
            // be 0, and 0 * inf is no zero).
            const B    pos   = lane_index + (q0 - q_begin);
            const auto valid = pos < double(q_end - q_begin);
            const B    once_l =
              Simd::select((pos < h1) | ((pos >= s0) & (pos < h2)), 1., B{});
            const B d[3]   = {xk[0] - c[0], xk[1] - c[1], xk[2] - c[2]};
            const B r2     = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            const B sigma2 = sigma * sigma;
            // Normal relative speed of every listed pair (each
            // can reach its cutoff before the next build),
            // approaching and separating alike: a step that
            // follows the pair symmetrically keeps leapfrog
            // time-reversible through the collision.
            const B dv = (vk[0] - c[3]) * d[0] + (vk[1] - c[4]) * d[1] +
                         (vk[2] - c[5]) * d[2];
            sums.closing2 =
              Simd::max(sums.closing2,
                        Simd::select(valid, dv * dv / (r2 * sigma2), 0.));
            const auto w = valid & (r2 < p.rc2 * sigma2);
            if (!Simd::any(w))
              continue; // nothing inside the cutoff: no force
            const B share = 0.5 + 0.5 * once_l;
            sums.neighbours += Simd::select(w, 1 + once_l, 0.);
            const B inv_r2 = 1 / r2;
            const B inv_r  = Simd::sqrt(inv_r2);
            const B rr     = r2 * inv_r;
            const B rcut   = p.rc * sigma;
            // Soft sphere, symmetric in i and j, shifted-force
            // form (force and energy continuous at the cutoff):
            //   F(r) = alpha gamma (sigma/r)^gamma / r - F_c,
            //   U(r) = alpha ((sigma/r)^gamma - u_c) + (r - r_c) F_c,
            // alpha = beta K sigma^3/(gamma (gamma+1)), F_c =
            // alpha gamma u_c / r_c (alpha/r_c ~ sigma^2).
            const B Kij   = 0.5 * (Kk + c[6]);
            const B a2    = p.alpha_factor * Kij * sigma2; // alpha / sigma
            const B alpha = a2 * sigma;
            const B s2    = sigma2 * inv_r2;
            B       s;
            if constexpr (Half == 0)
              s = Simd::pow(s2, 0.5 * p.gamma);
            else
              s = power_of<Half>(s2);
            const B Fc = a2 * (p.gamma * p.uc * p.inv_rc);
            B       Fm = alpha * p.gamma * s * inv_r - Fc; // |F|
            B       U  = alpha * (s - p.uc) + (rr - rcut) * Fc;
            B       k2 = alpha * (p.gamma * (p.gamma + 1)) * s * inv_r2;
            // Pressure potential (eqs. 10-11) made symmetric,
            // with c = (p_i r_i V_j + p_j r_j V_i)/2 and the
            // compressive pressures (p > 0 here, p <= 0 in the
            // paper's sign): F = c (1/r^2 - 1/r_c^2),
            // U = c (1/r - 1/r_c) + c (r - r_c)/r_c^2.
            if (p.any_pressure)
              {
                const B cp   = pressure_coefficients(p, k, jj);
                const B ir2c = 1 / (rcut * rcut);
                Fm += cp * (inv_r2 - ir2c);
                U += cp * (inv_r - 1 / rcut) + cp * (rr - rcut) * ir2c;
                k2 += 2 * cp * inv_r2 * inv_r;
              }
            const B fr = Simd::select(w, Fm * inv_r, 0.); // F = fr d
            sums.potential += Simd::select(w, share * U, 0.);
            // The particle's stiffness: the sum over its pairs.
            const B k2w = Simd::select(w, k2, 0.);
            ksk += k2w;
            if (p.any_fresh)
              {
                B fresh_lane;
                for (unsigned int l = 0; l < W; ++l)
                  fresh_lane[l] = fresh_slot[k] || fresh_slot[jj[l]] ? 1. : 0.;
                sums.created += Simd::select(w, share * fresh_lane * U, 0.);
              }
            B fj[3];
            for (unsigned int i = 0; i < 3; ++i)
              {
                fj[i] = fr * d[i];
                fk[i] += fj[i];
              }
            B fdj[3] = {B{}, B{}, B{}}, cdw = B{};
            if (p.damping > 0)
              {
                // -c (v_rel . n) n, c = 2 zeta sqrt(k m*), k at r_ij.
                B mj;
                for (unsigned int l = 0; l < W; ++l)
                  mj[l] = M[jj[l]];
                const B k0 = p.stiffness * Kij * sigma;
                // m_k m_j first: the same rounding from both sides of a pair.
                const B cd =
                  2 * p.damping * Simd::sqrt(k0 * (M[k] * mj) / (M[k] + mj));
                const B fd =
                  Simd::select(w, -cd * dv * inv_r2, 0.); // times d: -c (v.n) n
                cdw = Simd::select(w, cd, 0.);
                csk += cdw;
                for (unsigned int i = 0; i < 3; ++i)
                  {
                    fdj[i] = fd * d[i];
                    fdk[i] += fdj[i];
                  }
              }
            scatter_opposite(
              p, Simd::bits(w & (once_l > 0)), jj, fj, k2w, fdj, cdw);
          }
        for (unsigned int i = 0; i < 3; ++i)
          F[3 * k + i] += Simd::sum(fk[i]);
        KS[k] += Simd::sum(ksk);
        if (p.damping > 0)
          {
            for (unsigned int i = 0; i < 3; ++i)
              FD[3 * k + i] += Simd::sum(fdk[i]);
            CS[k] += Simd::sum(csk);
          }
      }

      /**
       * The chunk's forces are complete: hand them to the nodes (each
       * particle is one node, each slot in one chunk), with the damping
       * work over the step in @p r; returns the chunk's omega^2.
       */
      double
      hand_off_chunk(const PairPass    &p,
                     const unsigned int b,
                     const unsigned int e,
                     const double       dt,
                     Partial           &r)
      {
        const double *DEAL_II_RESTRICT IM            = p.IM;
        const double *DEAL_II_RESTRICT V             = p.V;
        const double *DEAL_II_RESTRICT F             = p.F;
        const double *DEAL_II_RESTRICT FD            = p.FD;
        const double *DEAL_II_RESTRICT KS            = p.KS;
        const double *DEAL_II_RESTRICT CS            = p.CS;
        double                        *force         = p.force;
        double                        *damping_force = p.damping_force;
        const unsigned int            *slot_node     = p.slot_node;
        const unsigned int            *order         = p.order;
        double                         omega2        = 0;
        // The largest eigenfrequency of the pair springs is bounded by
        // Gershgorin's theorem: omega^2 <= max_k 2 sum_j k_kj / m_k
        // (a particle in a dense pack has up to 18 pairs; the
        // largest single pair, k (1/m_k + 1/m_j), underestimates it
        // by that much and a pack without other stiffness blew up).
        // With pair damping, the dashpots c_kj likewise give the
        // damping rate beta <= max_k 2 sum_j c_kj / m_k, and the
        // central-difference step of a damped oscillator,
        // dt <= 2 / omega (sqrt(1 + xi^2) - xi), xi = beta / (2 omega),
        // is that of the frequency sqrt(omega^2 + beta^2 / 4) + beta / 2
        // (explicit damping alone: dt <= 2 / beta).
        for (unsigned int k = b; k < e; ++k)
          {
            const double w2 = 2 * KS[k] * IM[k];
            if (p.damping > 0)
              {
                const double beta = 2 * CS[k] * IM[k];
                const double w =
                  std::sqrt(w2 + 0.25 * beta * beta) + 0.5 * beta;
                omega2 = std::max(omega2, w * w);
              }
            else
              omega2 = std::max(omega2, w2);
            double *fi = force + 3 * slot_node[k];
            if (p.damping > 0)
              {
                double *fp = &damping_force[3 * order[k]];
                for (unsigned int i = 0; i < 3; ++i)
                  {
                    const double fd = FD[3 * k + i];
                    // Damping work over the step, trapezoidal as the
                    // contact's: last step's and this step's damping
                    // forces at v_{n+1/2}.
                    r.dissipation -= 0.5 * dt * (fp[i] + fd) * V[8 * k + i];
                    fp[i] = fd;
                    fi[i] -= F[3 * k + i] + fd;
                  }
              }
            else // no damping force, no work (damping_force stays 0)
              for (unsigned int i = 0; i < 3; ++i)
                fi[i] -= F[3 * k + i];
          }
        return omega2;
      }

      /** The pairs of chunk @p c (its slots' rows) into its partial
       *  sums @p r. */
      template <unsigned int Half>
      void
      chunk_pairs(const PairPass    &p,
                  const unsigned int c,
                  const double       dt,
                  Partial           &r)
      {
        constexpr unsigned int W = Simd::width;
        const unsigned int     b = c * p.pair_chunk,
                           e     = std::min(p.n, b + p.pair_chunk);
        std::fill(p.F + 3 * b, p.F + 3 * e, 0.);
        std::fill(p.KS + b, p.KS + e, 0.);
        if (p.damping > 0)
          std::fill(p.CS + b, p.CS + e, 0.);
        if (p.damping > 0)
          std::fill(p.FD + 3 * b, p.FD + 3 * e, 0.);
        ChunkSums   sums;
        Simd::Batch lane_index;
        for (unsigned int l = 0; l < W; ++l)
          lane_index[l] = l;
        for (unsigned int k = b; k < e; ++k)
          row_pairs<Half>(p, k, e, lane_index, sums);
        r.closing2   = std::max(0., Simd::max_lane(sums.closing2));
        r.potential  = Simd::sum(sums.potential);
        r.created    = Simd::sum(sums.created);
        r.neighbours = Simd::sum(sums.neighbours);
        r.omega2     = hand_off_chunk(p, b, e, dt, r);
      }
    } // namespace

    template <unsigned int Half>
    ParticleResult
    ParticleSystem::pair_forces(State::State &state, const double dt)
    {
      ParticleResult     result;
      const unsigned int n = node.size();
      // Whether any slot has a compressive pressure (known from the last
      // build on) or a particle created in the last update (until this
      // pass clears them): no scan of the slots in other passes.
      if (params.pressure_potential && pressure_in_slots < 0)
        pressure_in_slots = std::any_of(s_pressure.begin(),
                                        s_pressure.end(),
                                        [](const double p) { return p > 0; });
      PairPass p;
      p.n            = n;
      p.pair_chunk   = pair_chunk;
      p.any_pressure = params.pressure_potential && pressure_in_slots > 0;
      p.any_fresh =
        fresh_in_slots &&
        std::find(s_fresh.begin(), s_fresh.end(), 1) != s_fresh.end();
      const Power power(params.exponent);
      p.gamma        = params.exponent;
      p.rc           = params.cutoff_ratio;
      p.uc           = power(1 / (p.rc * p.rc)); // (sigma/r_c)^gamma
      p.rc2          = p.rc * p.rc;
      p.inv_rc       = 1 / p.rc;
      p.alpha_factor = params.stiffness / (p.gamma * (p.gamma + 1));
      p.damping      = params.damping;
      p.stiffness    = params.stiffness;
      p.force        = state.nodes.force.data();
      p.X            = xv;
      p.V            = xv + 3;
      p.K            = xv + 6;
      p.R8           = xv + 7;
      p.IM           = s_inv_mass.data();
      // Without pairs born overlapping (their own lengths) every pair's
      // length is the mean of the two radii, computed in the pass: the
      // list's lengths need not be read (8 bytes per entry less to
      // stream).
      p.mean_sigma                  = pair_sigma.empty();
      p.M                           = s_mass.data();
      p.P                           = s_pressure.data();
      p.R                           = s_reach.data();
      p.Vol                         = s_volume.data();
      p.fresh_slot                  = s_fresh.data();
      p.L                           = list.data();
      p.S                           = list_sigma.data();
      p.list_offset                 = list_offset.data();
      p.list_split                  = list_split.data();
      p.slot_node                   = slot_node.data();
      p.order                       = order.data();
      p.F                           = chunk_force.data();
      p.FD                          = chunk_damping.data();
      p.KS                          = chunk_stiffness.data();
      p.CS                          = chunk_viscosity.data();
      p.damping_force               = damping_force.data();
      const unsigned int   n_chunks = (n + pair_chunk - 1) / pair_chunk;
      std::vector<Partial> partials(n_chunks);
      dealii::parallel::apply_to_subranges(
        0u,
        n_chunks,
        [&](const unsigned int c_begin, const unsigned int c_end) {
          for (unsigned int c = c_begin; c < c_end; ++c)
            chunk_pairs<Half>(p, c, dt, partials[c]);
        },
        1);
      Partial sum;
      for (const auto &q : partials)
        sum.merge(q);
      if (fresh_in_slots)
        {
          std::fill(fresh.begin(), fresh.end(), 0);
          std::fill(s_fresh.begin(), s_fresh.end(), 0);
          fresh_in_slots = false;
        }
      result.potential     = sum.potential;
      result.dissipation   = sum.dissipation;
      result.created       = sum.created;
      result.omega2        = sum.omega2;
      neighbours_in_cutoff = sum.neighbours / n;
      // No listed pair moves by more than 1/20 of its length sigma_ij per
      // step along its line.
      if (sum.closing2 > 0)
        result.dt_motion = 0.05 / std::sqrt(sum.closing2);
      return result;
    }
  } // namespace Particles
} // namespace shatter
