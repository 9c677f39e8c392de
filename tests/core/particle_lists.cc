// The Verlet lists are kept while no pair can have come within its cutoff
// unlisted: a pair's distance changes by at most 2 max_i |u_i - c| for the
// moves u_i since the build and any common vector c, so a cloud that moves
// as a whole keeps its lists (doc/theory.md section 9).  The expanding
// cloud of 1331 particles (tests.h) runs for 2000 steps at rest and again
// moving at (400, -150, 250) m/s, with pair damping 0.05:
//  (1) every 400 steps of the moving run, the pair forces from its kept
//      lists equal those of a particle system built afresh on the same
//      state to 1e-12 of the largest force (no pair was missed; at least
//      3 of the 5 comparisons fall between builds), and so do the forces
//      of the run's own pass, which reads the positions and velocities
//      that the node pass wrote into the slots' records (at least 3 of
//      the comparisons);
//  (2) the moving run's energy balance closes to 1e-4 and its momentum
//      stays M v_0 to 1e-13 relative;
//  (3) the lists were rebuilt (the cloud expands), and the moving run
//      rebuilt them as often as the run at rest, give or take one (the
//      criterion is Galilean invariant; a criterion on the moves alone
//      would rebuild every few steps).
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
  const unsigned int steps = 2000;

  const std::string   prm_rest = particle_cloud_prm("0, 0, 0", 0.05, steps);
  const AllParameters rest     = parameters(prm_rest);
  Time::Simulator     at_rest(rest, quiet_run());
  at_rest.setup();
  at_rest.run();
  const unsigned int builds_rest =
    at_rest.particle_system()->n_neighbour_builds();

  const std::string prm_moving =
    particle_cloud_prm("400, -150, 250", 0.05, steps);
  const AllParameters params = parameters(prm_moving);
  Time::Simulator     sim(params, quiet_run());
  sim.setup();
  const auto p0 = total_momentum(sim.state().nodes);

  // (1) the kept lists against fresh ones on the same state.
  double       worst = 0, worst_own = 0;
  unsigned int on_kept_lists = 0, on_records = 0;
  for (unsigned int n = 1; n <= steps; ++n)
    {
      const unsigned int builds_step =
        sim.particle_system()->n_neighbour_builds();
      const bool by_node_pass = sim.particle_system()->owns_node_update();
      sim.step();
      if (n % 400 != 0)
        continue;
      // The run's own pair forces (no gravity, planes or elements: the
      // nodal forces are the pair forces), from the node pass's records
      // if it wrote them and the step kept the lists.
      const std::vector<double> own = sim.state().nodes.force;
      const bool                from_records =
        by_node_pass &&
        sim.particle_system()->n_neighbour_builds() == builds_step;
      Particles::ParticleSystem kept          = *sim.particle_system();
      const unsigned int        builds_before = kept.n_neighbour_builds();
      State::State              state         = sim.state();
      std::fill(state.nodes.force.begin(), state.nodes.force.end(), 0.);
      kept.compute(state, 1e-7);
      const std::vector<double> &fk = state.nodes.force;
      const std::vector<double>  ff = fresh_pair_forces(sim, params);
      // (A comparison right at a build compares fresh lists with fresh.)
      if (kept.n_neighbour_builds() == builds_before)
        ++on_kept_lists;
      double diff = 0, largest = 0;
      for (unsigned int i = 0; i < fk.size(); ++i)
        {
          diff    = std::max(diff, std::abs(fk[i] - ff[i]));
          largest = std::max(largest, std::abs(ff[i]));
        }
      AssertThrow(largest > 0, ExcMessage("no pair forces"));
      worst = std::max(worst, diff / largest);
      if (from_records)
        {
          ++on_records;
          double diff_own = 0;
          for (unsigned int i = 0; i < own.size(); ++i)
            diff_own = std::max(diff_own, std::abs(own[i] - ff[i]));
          worst_own = std::max(worst_own, diff_own / largest);
        }
    }
  deallog << "comparisons on kept lists: "
          << (on_kept_lists >= 3 ? "at least 3 of 5" : "FEWER") << std::endl;
  AssertThrow(on_kept_lists >= 3,
              ExcMessage("the lists were rebuilt at the comparisons"));
  check_below(
    "kept lists against fresh ones: largest force difference / largest force",
    worst,
    1e-12);
  deallog << "comparisons of the run's own pass on the node pass's records: "
          << (on_records >= 3 ? "at least 3 of 5" : "FEWER") << std::endl;
  AssertThrow(on_records >= 3,
              ExcMessage("the node pass wrote the records at " +
                         std::to_string(on_records) + " of the comparisons"));
  check_below(
    "own pass against fresh lists: largest force difference / largest force",
    worst_own,
    1e-12);

  // (2) the balances of the moving run.
  const auto p1 = total_momentum(sim.state().nodes);
  check_below("moving: total momentum change / initial",
              relative_change(p0, p1),
              1e-13);
  check_below("moving: relative energy error", sim.energy().error(), 1e-4);

  // (3) the builds.
  const unsigned int builds = sim.particle_system()->n_neighbour_builds();
  deallog << "list builds at rest: "
          << (builds_rest >= 2 ? "at least 2" : "fewer than 2")
          << ", moving as many, give or take one: "
          << (builds + 1 >= builds_rest && builds <= builds_rest + 1 ? "yes" :
                                                                       "NO")
          << std::endl;
  AssertThrow(builds_rest >= 2,
              ExcMessage("the lists were not rebuilt: nothing tested"));
  AssertThrow(builds + 1 >= builds_rest && builds <= builds_rest + 1,
              ExcMessage("moving: " + std::to_string(builds) +
                         " list builds, at rest " +
                         std::to_string(builds_rest)));
  // The cloud's travel over half the skin (`Search skin` 0.3 mean
  // diameters by default): the builds a criterion on the absolute moves
  // would have needed at least.
  const double travel =
    std::sqrt(400. * 400 + 150. * 150 + 250. * 250) * sim.time();
  const auto &radii       = sim.particle_system()->radii();
  double      mean_radius = 0;
  for (const double r : radii)
    mean_radius += r / radii.size();
  const double half_skin = 0.5 * 0.3 * 2 * mean_radius;
  deallog
    << "builds a criterion on the absolute moves would need: more than 100: "
    << (travel / half_skin > 100 ? "yes" : "NO") << std::endl;
  AssertThrow(travel / half_skin > 100,
              ExcMessage("the cloud hardly moved: nothing tested"));
  deallog << "OK" << std::endl;
}
