#include <deal.II/base/parallel.h>

#include <shatter/base/parallel.h>
#include <shatter/particles/particles.h>

#include <algorithm>
#include <cmath>

namespace shatter
{
  namespace Particles
  {
    void
    ParticleParameters::declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Particles");
      prm.declare_entry("Soft-sphere exponent",
                        "12",
                        Patterns::Double(1),
                        "Repulsion exponent gamma of the soft-sphere "
                        "potential U = alpha (r_ij/r)^gamma (paper eq. 9, with "
                        "the mean radius r_ij = (r_i + r_j)/2 for symmetry) "
                        "[-]; an even integer is fastest.");
      prm.declare_entry("Soft-sphere stiffness",
                        "0.5",
                        Patterns::Double(0),
                        "Pair stiffness at r = r_ij over K r_ij, K the bulk "
                        "modulus [-]; it sets alpha = stiffness K r_ij^3 / "
                        "(gamma (gamma + 1)).");
      prm.declare_entry("Cutoff ratio",
                        "1.5",
                        Patterns::Double(1),
                        "Cutoff distance of both pair potentials over the "
                        "mean radius r_ij [-]; the potentials are shifted to "
                        "zero there. Particles from mesh nodes are about "
                        "1.6 radii apart.");
      prm.declare_entry("Pressure potential",
                        "true",
                        Patterns::Bool(),
                        "The pressure potential of paper eqs. 10-11: particles "
                        "released under compression push each other apart.");
      prm.declare_entry("Pair damping",
                        "0",
                        Patterns::Double(0, 1),
                        "Viscous damping of the relative normal velocity of "
                        "pairs within the cutoff, as a fraction of the "
                        "critical damping of the pair at r = r_ij [-]; "
                        "0: collisions are elastic (the paper).");
      prm.declare_entry("Search skin",
                        "0.3",
                        Patterns::Double(0),
                        "Verlet skin of the neighbour lists over the mean "
                        "particle diameter [-]; the lists are rebuilt when a "
                        "particle has moved half of it.");
      prm.leave_subsection();
    }

    void
    ParticleParameters::parse_parameters(ParameterHandler &prm,
                                         const Parameters::InputFile &)
    {
      prm.enter_subsection("Particles");
      exponent           = prm.get_double("Soft-sphere exponent");
      stiffness          = prm.get_double("Soft-sphere stiffness");
      cutoff_ratio       = prm.get_double("Cutoff ratio");
      pressure_potential = prm.get_bool("Pressure potential");
      skin               = prm.get_double("Search skin");
      damping            = prm.get_double("Pair damping");
      prm.leave_subsection();
    }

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

      inline std::uint64_t
      cell_key(const long i, const long j, const long k)
      {
        // 21 bits per coordinate, offset to be positive.
        const std::uint64_t o = 1ULL << 20;
        return ((std::uint64_t(i + o) & 0x1FFFFF) << 42) |
               ((std::uint64_t(j + o) & 0x1FFFFF) << 21) |
               (std::uint64_t(k + o) & 0x1FFFFF);
      }

      struct Partial
      {
        double potential = 0, created = 0, omega2 = 0, neighbours = 0, speed = 0;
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
          speed = std::max(speed, o.speed);
          dissipation += o.dissipation;
          closing2 = std::max(closing2, o.closing2);
        }
      };
    } // namespace

    ParticleSystem::ParticleSystem(const ParticleParameters & params,
                                   const State::State &       state,
                                   const std::vector<double> &bulk_modulus,
                                   const std::vector<double> &density)
      : params(params)
    {
      const auto &nodes = state.nodes;
      node_bulk.resize(nodes.n);
      node_density.resize(nodes.n);
      for (unsigned int i = 0; i < nodes.n; ++i)
        {
          node_bulk[i]    = bulk_modulus[nodes.body[i]];
          node_density[i] = density[nodes.body[i]];
        }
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
          const unsigned int b = nodes.slot_offset[i], e = nodes.slot_offset[i + 1];
          if (b == e)
            continue;
          bool all_failed = true;
          for (unsigned int s = b; s < e && all_failed; ++s)
            all_failed = el.failed[nodes.slots[s] / 4] != 0;
          if (!all_failed)
            continue;
          // The hydrostatic pressure its failed elements hand to it
          // (volume-weighted), and their mean damage.
          double w = 0, p = 0, phi = 0;
          for (unsigned int s = b; s < e; ++s)
            {
              const unsigned int k  = nodes.slots[s] / 4;
              const double       wk = el.volume0[k];
              const double *     st = &el.stress[6 * k];
              w += wk;
              p += wk * (el.pressure.empty() ? -(st[0] + st[1] + st[2]) / 3 :
                                               el.pressure[k]);
              phi += wk * (el.damage.empty() ? 1. : el.damage[k]);
            }
          particle[i] = 1;
          node.push_back(i);
          const double V = nodes.mass[i] / node_density[i];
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
          reach.push_back(relax_births ?
                            std::min(radius.back(),
                                     std::sqrt(d2_min) / params.cutoff_ratio) :
                            radius.back());
          pressure.push_back(p / w);
          damage.push_back(phi / w);
          bulk.push_back(node_bulk[i]);
          mass.push_back(nodes.mass[i]);
          inv_mass.push_back(1 / nodes.mass[i]);
          fresh.push_back(1);
          ++n_new;
        }
      if (n_new > 0)
        {
          build_needed = true;
          double d = 0;
          for (const auto r : reach)
            d += 2 * r;
          skin_length = params.skin * d / reach.size();
        }
      return n_new;
    }

    void
    ParticleSystem::build_lists()
    {
      ++builds;
      build_needed       = false;
      const unsigned int n = node.size();
      x_build            = xp;
      double r_max       = 0;
      for (const auto r : reach)
        r_max = std::max(r_max, r);
      const double cell = params.cutoff_ratio * r_max + skin_length;
      const double inv  = 1 / cell;

      // Particles sorted by cell key (counting by sort), CSR over keys.
      std::vector<std::pair<std::uint64_t, unsigned int>> keyed(n);
      for (unsigned int k = 0; k < n; ++k)
        keyed[k] = {cell_key(long(std::floor(xp[3 * k] * inv)),
                             long(std::floor(xp[3 * k + 1] * inv)),
                             long(std::floor(xp[3 * k + 2] * inv))),
                    k};
      std::sort(keyed.begin(), keyed.end());
      // Open-addressing table from a cell key to its range in 'keyed'.
      std::vector<std::uint64_t> table_key;
      std::vector<unsigned int>  table_begin, table_end;
      {
        std::size_t size = 16;
        while (size < 2 * n)
          size *= 2;
        table_key.assign(size, ~0ULL);
        table_begin.assign(size, 0);
        table_end.assign(size, 0);
        for (unsigned int q = 0; q < n;)
          {
            const std::uint64_t key = keyed[q].first;
            unsigned int        e   = q;
            while (e < n && keyed[e].first == key)
              ++e;
            std::size_t h = (key * 0x9E3779B97F4A7C15ULL) >> 20 & (size - 1);
            while (table_key[h] != ~0ULL)
              h = (h + 1) & (size - 1);
            table_key[h]   = key;
            table_begin[h] = q;
            table_end[h]   = e;
            q              = e;
          }
      }
      const std::size_t mask = table_key.size() - 1;
      auto              find = [&](const std::uint64_t key, unsigned int &b, unsigned int &e) {
        std::size_t h = (key * 0x9E3779B97F4A7C15ULL) >> 20 & mask;
        while (table_key[h] != ~0ULL)
          {
            if (table_key[h] == key)
              {
                b = table_begin[h];
                e = table_end[h];
                return;
              }
            h = (h + 1) & mask;
          }
        b = e = 0;
      };

      std::vector<unsigned int> count(n, 0);
      auto visit = [&](const unsigned int k, auto &&emit) {
        const long ci = long(std::floor(xp[3 * k] * inv));
        const long cj = long(std::floor(xp[3 * k + 1] * inv));
        const long ck = long(std::floor(xp[3 * k + 2] * inv));
        for (long a = -1; a <= 1; ++a)
          for (long b = -1; b <= 1; ++b)
            for (long c = -1; c <= 1; ++c)
              {
                const std::uint64_t key = cell_key(ci + a, cj + b, ck + c);
                unsigned int        q0, q1;
                find(key, q0, q1);
                for (unsigned int q = q0; q < q1; ++q)
                  {
                    const unsigned int j = keyed[q].second;
                    if (j == k)
                      continue;
                    double d2 = 0;
                    for (unsigned int e = 0; e < 3; ++e)
                      {
                        const double d = xp[3 * k + e] - xp[3 * j + e];
                        d2 += d * d;
                      }
                    const double rl =
                      params.cutoff_ratio * 0.5 * (reach[k] + reach[j]) + skin_length;
                    if (d2 < rl * rl)
                      emit(j);
                  }
              }
      };
      dealii::parallel::apply_to_subranges(
        0u,
        n,
        [&](const unsigned int b, const unsigned int e) {
          for (unsigned int k = b; k < e; ++k)
            visit(k, [&](unsigned int) { ++count[k]; });
        },
        512);
      list_offset.assign(n + 1, 0);
      for (unsigned int k = 0; k < n; ++k)
        list_offset[k + 1] = list_offset[k] + count[k];
      list.resize(list_offset[n]);
      dealii::parallel::apply_to_subranges(
        0u,
        n,
        [&](const unsigned int b, const unsigned int e) {
          for (unsigned int k = b; k < e; ++k)
            {
              unsigned int pos = list_offset[k];
              visit(k, [&](const unsigned int j) { list[pos++] = j; });
            }
        },
        512);

      // The length of each pair: the mean interaction radius, or the
      // pair's own (smaller) length when it was born overlapping.
      list_sigma.resize(list.size());
      auto pair_key = [](const unsigned int a, const unsigned int b) {
        return (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
      };
      auto distance = [&](const unsigned int k, const unsigned int j) {
        double d2 = 0;
        for (unsigned int e = 0; e < 3; ++e)
          {
            const double d = xp[3 * k + e] - xp[3 * j + e];
            d2 += d * d;
          }
        return std::sqrt(d2);
      };
      for (unsigned int k = 0; k < n; ++k)
        for (unsigned int q = list_offset[k]; q < list_offset[k + 1]; ++q)
          {
            const unsigned int j = list[q];
            list_sigma[q]        = 0.5 * (reach[k] + reach[j]);
            if (!pair_sigma.empty())
              {
                const auto it = pair_sigma.find(pair_key(k, j));
                if (it != pair_sigma.end())
                  list_sigma[q] = it->second;
              }
          }
      // A particle born within the cutoff of another (a node that sat on a
      // fragment's surface next to a particle, two sides of a closed
      // crack): the pair starts at its cutoff, so the birth stores no
      // energy (theory section 9).  Both entries of the pair change.
      const double rc = params.cutoff_ratio;
      for (unsigned int k = 0; k < n; ++k)
        if (fresh[k] && relax_fresh)
          for (unsigned int q = list_offset[k]; q < list_offset[k + 1]; ++q)
            {
              const unsigned int j = list[q];
              const double       d = distance(k, j);
              if (d >= rc * list_sigma[q])
                continue;
              const double sigma = d / rc;
              pair_sigma[pair_key(k, j)] = sigma;
              list_sigma[q]              = sigma;
              for (unsigned int w = list_offset[j]; w < list_offset[j + 1]; ++w)
                if (list[w] == k)
                  list_sigma[w] = sigma;
            }
      // Forget the pairs that have separated beyond their normal cutoff
      // (neither potential acts there, so nothing jumps).
      for (auto it = pair_sigma.begin(); it != pair_sigma.end();)
        {
          const unsigned int k = it->first >> 32, j = it->first & 0xffffffffu;
          if (distance(k, j) > rc * 0.5 * (reach[k] + reach[j]))
            it = pair_sigma.erase(it);
          else
            ++it;
        }
    }

    ParticleResult
    ParticleSystem::compute(State::State &state, const double dt)
    {
      ParticleResult     result;
      const unsigned int n = node.size();
      if (n == 0)
        return result;
      auto &nodes = state.nodes;
      xp.resize(3 * n);
      damping_force.resize(3 * n, 0.);
      double max_move2 = 0;
      vp.resize(3 * n);
      // Gathered positions and velocities (locality in the pair loop).
      for (unsigned int k = 0; k < n; ++k)
        for (unsigned int d = 0; d < 3; ++d)
          {
            xp[3 * k + d] = nodes.x[3 * node[k] + d];
            vp[3 * k + d] = nodes.v[3 * node[k] + d];
          }
      if (!build_needed && x_build.size() == xp.size())
        for (unsigned int k = 0; k < n; ++k)
          {
            double d2 = 0;
            for (unsigned int d = 0; d < 3; ++d)
              {
                const double m = xp[3 * k + d] - x_build[3 * k + d];
                d2 += m * m;
              }
            max_move2 = std::max(max_move2, d2);
          }
      if (build_needed || 4 * max_move2 > skin_length * skin_length)
        build_lists();

      bool any_pressure = false;
      if (params.pressure_potential)
        for (const auto p : pressure)
          any_pressure = any_pressure || p > 0;
      const Power  power(params.exponent);
      const double gamma = params.exponent;
      const double rc    = params.cutoff_ratio;
      const double s2c   = 1 / (rc * rc);
      const double uc    = power(s2c); // (sigma/r_c)^gamma
      const double rc2   = rc * rc;
      const double inv_rc = 1 / rc;
      const double alpha_factor = params.stiffness / (gamma * (gamma + 1));
      double *     force = nodes.force.data();
      std::vector<Partial> partials;
      const Partial        sum = Parallel::chunked_reduce(
        0u,
        n,
        [&](const unsigned int b, const unsigned int e, Partial &r) {
          for (unsigned int k = b; k < e; ++k)
            {
              const double *xk = &xp[3 * k];
              double        f[3] = {0, 0, 0};
              const double *vk   = &vp[3 * k];
              double        fdk[3] = {0, 0, 0};
              const double  Kk  = bulk[k];
              const double  imk = inv_mass[k];
              double        closing2 = r.closing2, omega2 = r.omega2;
              double        potential = 0, created = 0, neighbours = 0;
              for (unsigned int q = list_offset[k]; q < list_offset[k + 1]; ++q)
                {
                  const unsigned int j = list[q];
                  const double       d[3] = {xk[0] - xp[3 * j],
                                             xk[1] - xp[3 * j + 1],
                                             xk[2] - xp[3 * j + 2]};
                  const double       r2    = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                  // The paper's r_i, symmetric: the pair's length.
                  const double sigma  = list_sigma[q];
                  const double sigma2 = sigma * sigma;
                  {
                    // Normal relative speed of the pair (every pair of the
                    // lists can reach its cutoff before the next build),
                    // approaching and separating alike: a step that follows
                    // the pair symmetrically keeps leapfrog time-reversible
                    // through the collision.  (dv/(r sigma))^2 > closing2
                    // without a division.
                    const double *vj = &vp[3 * j];
                    const double  dv = (vk[0] - vj[0]) * d[0] +
                                      (vk[1] - vj[1]) * d[1] +
                                      (vk[2] - vj[2]) * d[2];
                    if (dv * dv > closing2 * r2 * sigma2)
                      closing2 = dv * dv / (r2 * sigma2);
                  }
                  if (r2 >= rc2 * sigma2)
                    continue;
                  neighbours += 1;
                  const double inv_r2 = 1 / r2;
                  const double inv_r  = std::sqrt(inv_r2);
                  const double rr     = r2 * inv_r;
                  const double rcut   = rc * sigma;
                  // Soft sphere, symmetric in i and j, shifted-force form
                  // (force and energy continuous at the cutoff):
                  //   F(r) = alpha gamma (sigma/r)^gamma / r - F_c,
                  //   U(r) = alpha ((sigma/r)^gamma - u_c) + (r - r_c) F_c,
                  // alpha = beta K sigma^3/(gamma (gamma+1)), F_c = alpha
                  // gamma u_c / r_c (no division: alpha/r_c ~ sigma^2).
                  const double Kij   = 0.5 * (Kk + bulk[j]);
                  const double a2    = alpha_factor * Kij * sigma2; // alpha / sigma
                  const double alpha = a2 * sigma;
                  const double s     = power(sigma2 * inv_r2);
                  const double Fc    = a2 * gamma * uc * inv_rc;
                  double       Fm    = alpha * gamma * s * inv_r - Fc; // |F|
                  double       U     = alpha * (s - uc) + (rr - rcut) * Fc;
                  double       k2    = alpha * gamma * (gamma + 1) * s * inv_r2;
                  // Pressure potential (eqs. 10-11) made symmetric, with
                  // c = (p_i r_i V_j + p_j r_j V_i)/2 and the compressive
                  // pressures (p > 0 here, p <= 0 in the paper's sign):
                  // F = c (1/r^2 - 1/r_c^2), U = c (1/r - 1/r_c) + c (r - r_c)/r_c^2.
                  if (any_pressure)
                    {
                      const double c = 0.5 * (std::max(pressure[k], 0.) *
                                                reach[k] * volume[j] +
                                              std::max(pressure[j], 0.) *
                                                reach[j] * volume[k]);
                      if (c > 0)
                        {
                          Fm += c * (inv_r2 - 1 / (rcut * rcut));
                          U += c * (inv_r - 1 / rcut) + c * (rr - rcut) / (rcut * rcut);
                          k2 += 2 * c * inv_r2 * inv_r;
                        }
                    }
                  const double fr = Fm * inv_r; // F = fr d
                  for (unsigned int e2 = 0; e2 < 3; ++e2)
                    f[e2] += fr * d[e2];
                  if (params.damping > 0)
                    {
                      // -c (v_rel . n) n, c = 2 zeta sqrt(k m*), k at r_ij.
                      const double *vj = &vp[3 * j];
                      const double  vn = ((vk[0] - vj[0]) * d[0] + (vk[1] - vj[1]) * d[1] +
                                         (vk[2] - vj[2]) * d[2]);
                      const double  k0 = params.stiffness * Kij * sigma;
                      const double  c  = 2 * params.damping *
                                       std::sqrt(k0 * mass[k] * mass[j] / (mass[k] + mass[j]));
                      const double  fd = -c * vn * inv_r2; // times d: -c (v.n) n
                      for (unsigned int e2 = 0; e2 < 3; ++e2)
                        fdk[e2] += fd * d[e2];
                    }
                  potential += U;
                  if (fresh[k] || fresh[j])
                    created += U;
                  omega2 = std::max(omega2, k2 * (imk + inv_mass[j]));
                }
              r.closing2 = closing2;
              r.omega2   = omega2;
              r.potential += 0.5 * potential;
              r.created += 0.5 * created;
              r.neighbours += neighbours;
              // Damping work over the step, trapezoidal as the contact's:
              // last step's and this step's damping forces at v_{n+1/2}.
              double *fp = &damping_force[3 * k];
              for (unsigned int e2 = 0; e2 < 3; ++e2)
                {
                  r.dissipation -= 0.5 * dt * (fp[e2] + fdk[e2]) * vk[e2];
                  fp[e2] = fdk[e2];
                  f[e2] += fdk[e2];
                }
              // Each particle is one node: no other thread writes it.
              double *fi = force + 3 * node[k];
              for (unsigned int e2 = 0; e2 < 3; ++e2)
                fi[e2] -= f[e2];
            }
        },
        partials);
      std::fill(fresh.begin(), fresh.end(), 0);
      result.potential      = sum.potential;
      result.dissipation = sum.dissipation;
      result.created        = sum.created;
      result.omega2         = sum.omega2;
      neighbours_in_cutoff  = sum.neighbours / n;
      // No listed pair moves by more than 1/20 of its length sigma_ij per
      // step along its line.
      if (sum.closing2 > 0)
        result.dt_motion = 0.05 / std::sqrt(sum.closing2);
      return result;
    }
  } // namespace Particles
} // namespace shatter
