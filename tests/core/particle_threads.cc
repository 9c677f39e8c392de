// The particle pair loop uses Newton's third law inside fixed chunks of
// Morton-sorted slots and evaluates pairs across chunks from both sides
// (doc/theory.md section 9).  A compressed cloud of 1331 particles (an
// 11^3 lattice, cutoff 2.4 mean radii: 6 chunks of 256 slots, so many
// pairs cross chunks), no gravity, no planes, pair damping 0.05, expands
// for 2000 steps (3 list builds):
//  (1) its total momentum stays M v_0 to 1e-13 relative (the pair forces,
//      damping included, cancel in pairs across chunks as inside them);
//  (2) the energy balance closes to 1e-4: the time step is bounded by the
//      summed pair stiffnesses and dashpots of each particle (with the
//      largest single pair's stiffness alone this pack blew up in 3 steps);
//  (3) the cloud did interact: more than 0.1 % of its initial pair
//      potential energy has been released (the lattice's interior is in
//      balance; its faces move);
//  (4) on the state at the end, the pair forces computed by fresh particle
//      systems with 1 and with 2 threads are bitwise identical, and they
//      sum to zero to 1e-14 of the sum of their magnitudes;
//  (5) the whole run with 1 thread ends bitwise where the run with 2
//      threads did (positions and velocities of every particle).  Until
//      the set-up took element volumes and lumped masses from the vertices
//      rather than from FEValues' JxW, 38 of the 1331 masses differed in
//      the last bit between 1 and 2 threads, and the runs drifted apart.
#include <deal.II/base/multithread_info.h>

#include <shatter/time/simulator.h>

#include "../tests.h"

using namespace shatter;
using namespace shatter_tests;
using namespace dealii;

int
main()
{
  initlog();
  MultithreadInfo::set_thread_limit(2);
  const std::string   prm    = particle_cloud_prm("3, -1, 2", 0.05, 2000);
  const AllParameters params = parameters(prm);
  Time::Simulator     sim(params, quiet_run());
  sim.setup();
  const auto &nodes = sim.state().nodes;
  const auto  p0    = total_momentum(nodes);
  sim.step(); // the first pair pass
  const double potential0 = sim.energy().particle_potential;
  sim.run();
  const auto  p1 = total_momentum(nodes);
  const auto *ps = sim.particle_system();
  AssertThrow(ps && ps->n_particles() == 1331, ExcMessage("1331 particles"));
  deallog << "particles: " << ps->n_particles() << ", list builds: "
          << (ps->n_neighbour_builds() >= 3 ? "at least 3" : "fewer than 3")
          << std::endl;
  AssertThrow(ps->n_neighbour_builds() >= 3,
              ExcMessage("the lists were not rebuilt"));
  check_below("total momentum change / initial",
              relative_change(p0, p1),
              1e-13);
  check_below("relative energy error", sim.energy().error(), 1e-4);
  const double potential = sim.energy().particle_potential;
  deallog << "pair potential released: more than 0.1 %: "
          << (potential < 0.999 * potential0 ? "yes" : "NO") << std::endl;
  AssertThrow(potential < 0.999 * potential0,
              ExcMessage("the cloud did not interact: the test tests nothing"));

  // (4) the pair forces on the final state, with 1 and 2 threads.
  auto forces = [&](const unsigned int threads) {
    MultithreadInfo::set_thread_limit(threads);
    return fresh_pair_forces(sim, params);
  };
  const std::vector<double> f1 = forces(1), f2 = forces(2);
  double                    sum[3] = {0, 0, 0}, magnitude = 0;
  for (unsigned int i = 0; i < nodes.n; ++i)
    for (unsigned int d = 0; d < 3; ++d)
      {
        sum[d] += f1[3 * i + d];
        magnitude += std::abs(f1[3 * i + d]);
      }
  AssertThrow(magnitude > 0, ExcMessage("no pair forces"));
  const bool same = f1 == f2;
  deallog << "pair forces with 1 and 2 threads bitwise identical: "
          << (same ? "yes" : "NO") << std::endl;
  AssertThrow(same, ExcMessage("the pair forces depend on the thread count"));
  check_below("|sum of the pair forces| / sum of their magnitudes",
              std::sqrt(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]) /
                magnitude,
              1e-14);

  // (5) the whole run again, with 1 thread.
  MultithreadInfo::set_thread_limit(1);
  Time::Simulator again(params, quiet_run());
  again.setup();
  again.run();
  const bool same_run =
    again.state().nodes.x == nodes.x && again.state().nodes.v == nodes.v;
  deallog << "whole run with 1 and 2 threads bitwise identical: "
          << (same_run ? "yes" : "NO") << std::endl;
  AssertThrow(same_run, ExcMessage("the run depends on the thread count"));
  deallog << "OK" << std::endl;
}
