// Objectivity of the stress update.  (1) A block with a uniform prestress
// sigma_0 is rotated rigidly by 90 degrees about a tilted axis in 100 steps
// (nodes moved by exact incremental rotations): every element must end with
// R sigma_0 R^T (relative error < 1e-6).  (2) A stress-free block spun by a
// full turn in 1000 steps stays stress-free up to round-off
// (max |sigma| / E < 1e-12).
#include <deal.II/base/tensor.h>

#include <deal.II/physics/transformations.h>

#include <shatter/time/simulator.h>

#include "../tests.h"

using namespace shatter;
using namespace shatter_tests;
using namespace dealii;

namespace
{

  /** Rotate all nodes rigidly by angle/steps per step; return R. */
  Tensor<2, 3>
  rotate(Time::Simulator    &sim,
         const Tensor<1, 3> &axis,
         const double        angle,
         const unsigned int  steps)
  {
    const double       dt = 1e-6;
    const Tensor<2, 3> dR =
      Physics::Transformations::Rotations::rotation_matrix_3d(axis /
                                                                axis.norm(),
                                                              angle / steps);
    Tensor<2, 3> R     = unit_symmetric_tensor<3>();
    auto        &nodes = sim.state().nodes;
    for (unsigned int k = 0; k < steps; ++k)
      {
        for (unsigned int i = 0; i < nodes.n; ++i)
          {
            Tensor<1, 3> x;
            for (unsigned int d = 0; d < 3; ++d)
              x[d] = nodes.x[3 * i + d];
            const Tensor<1, 3> y = dR * x;
            for (unsigned int d = 0; d < 3; ++d)
              {
                nodes.v[3 * i + d] = (y[d] - x[d]) / dt;
                nodes.x[3 * i + d] = y[d];
              }
          }
        const auto r = sim.integrator_data().element_pass(dt);
        AssertThrow(r.bad_element == numbers::invalid_unsigned_int,
                    ExcInternalError());
        R = dR * R;
      }
    return R;
  }
} // namespace

int
main()
{
  initlog();
  const AllParameters params = test_scene("objectivity.prm");
  Time::RunOptions    options;
  options.overwrite = true;
  options.verbose   = false;
  {
    Time::Simulator sim(params, options);
    sim.setup();
    auto &el = sim.state().elements;
    // sigma_0 in unrolled order xx yy zz xy xz yz [Pa].
    const double s0[6] = {100e6, -50e6, 20e6, 30e6, -40e6, 10e6};
    for (unsigned int e = 0; e < el.n; ++e)
      for (unsigned int k = 0; k < 6; ++k)
        el.stress[6 * e + k] = s0[k];
    const Tensor<2, 3> R =
      rotate(sim, Tensor<1, 3>({1., 2., 3.}), M_PI / 2, 100);
    SymmetricTensor<2, 3> sigma0;
    for (unsigned int k = 0; k < 6; ++k)
      sigma0.access_raw_entry(k) = s0[k];
    const SymmetricTensor<2, 3> expected =
      symmetrize(Tensor<2, 3>(R * Tensor<2, 3>(sigma0) * transpose(R)));
    double err = 0;
    for (unsigned int e = 0; e < el.n; ++e)
      {
        SymmetricTensor<2, 3> s;
        for (unsigned int k = 0; k < 6; ++k)
          s.access_raw_entry(k) = el.stress[6 * e + k];
        err = std::max(err, (s - expected).norm() / expected.norm());
      }
    deallog << "elements: " << el.n << std::endl;
    check_below(
      "prestressed block rotated by 90 degrees: max |sigma - R sigma0 "
      "R^T| / |sigma0|",
      err,
      1e-6);
  }
  {
    Time::Simulator sim(params, options);
    sim.setup();
    rotate(sim, Tensor<1, 3>({-1., 0.5, 2.}), 2 * M_PI, 1000);
    double smax = 0;
    for (const double s : sim.state().elements.stress)
      smax = std::max(smax, std::abs(s));
    check_below("stress-free block spun by a full turn: max |sigma| / E",
                smax / 200e9,
                1e-12);
  }
  deallog << "OK" << std::endl;
}
