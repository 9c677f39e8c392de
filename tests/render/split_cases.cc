// Tetrahedral splitting (paper section 4.1): a failed tetrahedron with
// edge neighbours that set the owners of its vertices, in the split cases
// 1-1-1-1 (four particles), 2-1-1 (a fragment holds an edge, two
// particles), 2-2 (two fragments hold opposite edges) and 3-1 (a fragment
// holds a face, one particle).  In the reference configuration every
// owner's surface is closed and consistently oriented, and the enclosed
// volumes add up to the mesh volume (relative error < 1e-10).  Then the
// particle moves away: its piece keeps its volume (its virtual tetrahedron
// moves with it) and stays closed.  Coherence: a tetrahedron passing from
// case 3-1 to 1-1-1-1 between two frames (the fragment's last element
// fails) keeps its pieces' shapes continuous: with the frames' history no
// point of the second frame is farther from the first frame's points than
// the largest motion of a vertex between them.
//
// Rotating virtual tetrahedra (paper eqs. 12-14): in case 2-2, one fragment
// turned by 60 degrees, stretched by 1.3 and moved: its pieces follow it
// exactly (each of their points is the transformed point, to 1e-12), with
// and without the frames' history; translated virtual tetrahedra would be
// off by more than a tenth of the element.  Damage-placed split points
// (section 4.2): nodal damage 0 at node 0 and 1 elsewhere, threshold 0.3:
// the points of edges 01, 02, 03 lie at 0.3 of the edge from node 0 (to
// 1e-12), the pieces stay closed and add up to the volume (1e-10).
// Shards, not needles: pieces first seen after their nodes flew apart keep
// their reference shape (Render/Stretch limit).

#include <shatter/output/state_file.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "../tests.h"

#include "reconstruction.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

namespace
{
  using P = std::array<double, 3>;

  double
  signed_volume(const P &a, const P &b, const P &c, const P &d)
  {
    const P u{{b[0] - a[0], b[1] - a[1], b[2] - a[2]}},
      v{{c[0] - a[0], c[1] - a[1], c[2] - a[2]}},
      w{{d[0] - a[0], d[1] - a[1], d[2] - a[2]}};
    return (u[0] * (v[1] * w[2] - v[2] * w[1]) -
            u[1] * (v[0] * w[2] - v[2] * w[0]) +
            u[2] * (v[0] * w[1] - v[1] * w[0])) /
           6;
  }
} // namespace

int
main()
{
  initlog();
  // The tetrahedron 0..3 and an edge neighbour on each of its edges 01 and
  // 23 (sharing only that edge), and a face neighbour on face 012.
  std::vector<P>                           x     = {{{0, 0, 0}},
                                                    {{1, 0, 0}},
                                                    {{0, 1, 0}},
                                                    {{0, 0, 1}},
                                                    {{0.5, -0.6, -0.3}},
                                                    {{0.5, -0.3, -0.8}}, // edge 01
                                                    {{-0.4, 0.9, 0.9}},
                                                    {{-0.8, 0.4, 0.8}}, // edge 23
                                                    {{0.4, 0.4, -0.7}}}; // face 012
  std::vector<std::array<unsigned int, 4>> tets  = {{{0, 1, 2, 3}},
                                                    {{0, 1, 4, 5}},
                                                    {{2, 3, 6, 7}},
                                                    {{0, 2, 1, 8}}};
  double                                   total = 0;
  for (auto &t : tets)
    {
      if (signed_volume(x[t[0]], x[t[1]], x[t[2]], x[t[3]]) < 0)
        std::swap(t[2], t[3]);
      total += signed_volume(x[t[0]], x[t[1]], x[t[2]], x[t[3]]);
    }
  Output::StateFile          m;
  std::vector<double>        x0;
  std::vector<std::uint32_t> tv, eb(tets.size(), 0), nb(x.size(), 0);
  for (const auto &p : x)
    x0.insert(x0.end(), p.begin(), p.end());
  for (const auto &t : tets)
    tv.insert(tv.end(), t.begin(), t.end());
  m.add("x0", x0);
  m.add("tets", tv);
  m.add("element_body", eb);
  m.add("node_body", nb);
  m.write("mesh.bin");
  const auto mesh = Render::RenderMesh::read("mesh.bin");

  struct Case
  {
    std::string               name;
    std::vector<std::uint8_t> failed;   // per element
    std::vector<std::uint8_t> particle; // per node
  };
  // Elements: 0 the split one, 1 edge-01 neighbour, 2 edge-23 neighbour,
  // 3 face-012 neighbour.  A failed neighbour's outer nodes are particles.
  const std::vector<Case> cases = {
    {"1-1-1-1", {1, 1, 1, 1}, {1, 1, 1, 1, 1, 1, 1, 1, 1}},
    {"2-1-1", {1, 0, 1, 1}, {0, 0, 1, 1, 0, 0, 1, 1, 1}},
    {"2-2", {1, 0, 0, 1}, {0, 0, 0, 0, 0, 0, 0, 0, 1}},
    {"3-1", {1, 1, 1, 0}, {0, 0, 0, 1, 1, 1, 1, 1, 0}}};
  for (const auto &c : cases)
    {
      const auto r = Render::reconstruct(mesh, x0, c.failed, c.particle);
      std::set<unsigned int> owners(r.owner.begin(), r.owner.end());
      double                 sum    = 0;
      bool                   closed = true;
      for (const auto o : owners)
        {
          sum += Render::enclosed_volume(r, o);
          closed = closed && Render::is_closed(r, o);
        }
      deallog << c.name << ": " << owners.size()
              << " pieces, closed and oriented: " << (closed ? "yes" : "NO")
              << std::endl;
      AssertThrow(closed, ExcMessage(c.name + ": a piece is not closed"));
      check_relative(c.name + ": volume of the pieces [m^3]",
                     sum,
                     total,
                     1e-10);
    }

  // 3-1 with the particle (node 3) moved by (0.3, -0.2, 2): its piece moves
  // with it, closed and of the same volume.
  {
    const auto &c  = cases[3];
    const auto  r0 = Render::reconstruct(mesh, x0, c.failed, c.particle);
    auto        x1 = x0;
    x1[9] += 0.3;
    x1[10] -= 0.2;
    x1[11] += 2;
    const auto         r1 = Render::reconstruct(mesh, x1, c.failed, c.particle);
    const unsigned int p3 = r0.n_fragments + 3;
    deallog << "moved particle's piece closed: "
            << (Render::is_closed(r1, p3) ? "yes" : "NO") << std::endl;
    AssertThrow(Render::is_closed(r1, p3),
                ExcMessage("moved piece not closed"));
    check_relative("moved particle's piece volume [m^3]",
                   Render::enclosed_volume(r1, p3),
                   Render::enclosed_volume(r0, p3),
                   1e-10);
  }
  {
    // Frame A: 3-1, sheared (x += 0.2 z: away from the reference, so that
    // pieces placed from the reference shape would jump); frame B: 1-1-1-1
    // after every node moved by up to 1e-3 more.
    Render::ReconstructionHistory history;
    const auto                   &a  = cases[3];
    auto                          xA = x0;
    for (unsigned int v = 0; v < xA.size() / 3; ++v)
      xA[3 * v] += 0.2 * xA[3 * v + 2];
    const auto rA =
      Render::reconstruct(mesh, xA, a.failed, a.particle, &history);
    auto     xB     = xA;
    double   motion = 0;
    unsigned seed   = 7;
    for (auto &c : xB)
      {
        seed           = seed * 1103515245u + 12345u;
        const double d = 1e-3 * (((seed >> 16) % 2001) / 1000. - 1);
        c += d;
      }
    for (unsigned int v = 0; v < xB.size() / 3; ++v)
      {
        double d2 = 0;
        for (unsigned int k = 0; k < 3; ++k)
          d2 +=
            (xB[3 * v + k] - xA[3 * v + k]) * (xB[3 * v + k] - xA[3 * v + k]);
        motion = std::max(motion, std::sqrt(d2));
      }
    const auto &b = cases[0];
    const auto  rB =
      Render::reconstruct(mesh, xB, b.failed, b.particle, &history);
    // The pieces of the split tetrahedron (element 0) in frame B against
    // frame A's: its pieces' points and the 1-1-1-1 points of its vertices
    // in frame A (where a new interface opens -- the particles 0, 1, 2 part
    // along face 012 -- its points start there).
    std::vector<double> candidates;
    for (std::size_t j = 0; j < rA.position.size(); ++j)
      if (rA.element[j / 9] == 0)
        candidates.push_back(rA.position[j]);
    {
      const auto &t = tets[0];
      for (unsigned int mask = 1; mask < 16; ++mask)
        {
          double       c[3] = {0, 0, 0};
          unsigned int n    = 0;
          for (unsigned int a = 0; a < 4; ++a)
            if (mask & (1u << a))
              {
                for (unsigned int k = 0; k < 3; ++k)
                  c[k] += xA[3 * t[a] + k];
                ++n;
              }
          for (unsigned int k = 0; k < 3; ++k)
            candidates.push_back(c[k] / n);
        }
    }
    double jump = 0;
    for (std::size_t i = 0; i < rB.position.size(); i += 3)
      {
        if (rB.element[i / 9] != 0)
          continue;
        double best = 1e300;
        for (std::size_t j = 0; j < candidates.size(); j += 3)
          {
            double d2 = 0;
            for (unsigned int k = 0; k < 3; ++k)
              d2 += (rB.position[i + k] - candidates[j + k]) *
                    (rB.position[i + k] - candidates[j + k]);
            best = std::min(best, d2);
          }
        jump = std::max(jump, std::sqrt(best));
      }
    check_below(
      "3-1 -> 1-1-1-1: largest jump of a point / largest vertex motion",
      jump / motion,
      1 + 1e-9);
    // The same without the history: the new particles' pieces take their
    // reference shape and jump by the shear.
    const auto rB0   = Render::reconstruct(mesh, xB, b.failed, b.particle);
    double     jump0 = 0;
    for (std::size_t i = 0; i < rB0.position.size(); i += 3)
      {
        if (rB0.element[i / 9] != 0)
          continue;
        double best = 1e300;
        for (std::size_t j = 0; j < candidates.size(); j += 3)
          {
            double d2 = 0;
            for (unsigned int k = 0; k < 3; ++k)
              d2 += (rB0.position[i + k] - candidates[j + k]) *
                    (rB0.position[i + k] - candidates[j + k]);
            best = std::min(best, d2);
          }
        jump0 = std::max(jump0, std::sqrt(best));
      }
    deallog
      << "without the history the pieces jump (more than 10x the motion): "
      << (jump0 > 10 * motion ? "yes" : "NO") << std::endl;
    AssertThrow(jump0 > 10 * motion,
                ExcMessage("the coherence test does not discriminate"));
  }
  {
    // Case 2-2: fragment A = element 1 (nodes 0, 1, 4, 5), fragment B =
    // element 2 (nodes 2, 3, 6, 7).  A turns by 60 degrees about an oblique
    // axis through its centroid, stretches by 1.3 and moves by (0.4, -1, 2).
    const auto  &c   = cases[2];
    const double ang = M_PI / 3, scale = 1.3;
    double       axis[3] = {1, 2, -0.5};
    const double la =
      std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    for (auto &a : axis)
      a /= la;
    double       R[3][3];
    const double co = std::cos(ang), si = std::sin(ang);
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        R[i][j] = (i == j ? co : 0) + (1 - co) * axis[i] * axis[j];
    R[0][1] -= si * axis[2];
    R[1][0] += si * axis[2];
    R[0][2] += si * axis[1];
    R[2][0] -= si * axis[1];
    R[1][2] -= si * axis[0];
    R[2][1] += si * axis[0];
    const unsigned int A[4]      = {0, 1, 4, 5};
    double             centre[3] = {0, 0, 0};
    for (const auto v : A)
      for (unsigned int k = 0; k < 3; ++k)
        centre[k] += x0[3 * v + k] / 4;
    const double shift[3] = {0.4, -1, 2};
    auto         move     = [&](const double *p, double *q) {
      for (unsigned int i = 0; i < 3; ++i)
        {
          q[i] = centre[i] + shift[i];
          for (unsigned int j = 0; j < 3; ++j)
            q[i] += scale * R[i][j] * (p[j] - centre[j]);
        }
    };
    auto x1 = x0;
    for (const auto v : A)
      move(&x0[3 * v], &x1[3 * v]);
    for (const bool with_history : {true, false})
      for (const bool rotate : {true, false})
        {
          Render::ReconstructionOptions o;
          o.rotate = rotate;
          Render::ReconstructionHistory h;
          auto                         *hp = with_history ? &h : nullptr;
          const auto                    r0 =
            Render::reconstruct(mesh, x0, c.failed, c.particle, hp, nullptr, o);
          const auto r1 =
            Render::reconstruct(mesh, x1, c.failed, c.particle, hp, nullptr, o);
          AssertThrow(r0.position.size() == r1.position.size(),
                      ExcMessage("the frames differ in their triangles"));
          // Fragment A: the owner of node 0's unfailed element.
          // Fragment A: the owner of element 1's boundary faces.
          const auto first =
            std::find(r0.element.begin(), r0.element.end(), 1u) -
            r0.element.begin();
          const unsigned int fa  = r0.owner[first];
          double             err = 0;
          for (std::size_t t = 0; t < r0.owner.size(); ++t)
            if (r0.owner[t] == fa && r0.element[t] == 0)
              for (unsigned int v = 0; v < 3; ++v)
                {
                  double q[3];
                  move(&r0.position[9 * t + 3 * v], q);
                  for (unsigned int k = 0; k < 3; ++k)
                    err =
                      std::max(err,
                               std::abs(q[k] - r1.position[9 * t + 3 * v + k]));
                }
          const std::string what =
            std::string(rotate ? "rotating" : "translating") +
            " virtual tetrahedra, " + (with_history ? "with" : "without") +
            " history";
          if (rotate)
            check_below(what +
                          ": pieces of the turned fragment off its motion [m]",
                        err,
                        1e-12);
          else
            {
              deallog
                << what
                << ": pieces off the fragment's motion by more than 0.1 m: "
                << (err > 0.1 ? "yes" : "NO") << std::endl;
              AssertThrow(err > 0.1,
                          ExcMessage(
                            "the rotation test does not discriminate"));
            }
        }
  }
  {
    // Damage-placed split points, case 1-1-1-1.
    const auto         &c = cases[0];
    std::vector<double> damage(x.size(), 1.);
    damage[0] = 0;
    Render::ReconstructionOptions o;
    o.damage_threshold = 0.3;
    Render::ReconstructionHistory h;
    const auto                    r =
      Render::reconstruct(mesh, x0, c.failed, c.particle, &h, &damage, o);
    std::set<unsigned int> owners(r.owner.begin(), r.owner.end());
    double                 sum    = 0;
    bool                   closed = true;
    for (const auto ow : owners)
      {
        sum += Render::enclosed_volume(r, ow);
        closed = closed && Render::is_closed(r, ow);
      }
    deallog << "damage-placed points: closed and oriented: "
            << (closed ? "yes" : "NO") << std::endl;
    AssertThrow(closed,
                ExcMessage("damage-placed points: a piece is not closed"));
    check_relative("damage-placed points: volume of the pieces [m^3]",
                   sum,
                   total,
                   1e-10);
    for (const unsigned int b : {1u, 2u, 3u})
      {
        double expected[3], best = 1e300;
        for (unsigned int k = 0; k < 3; ++k)
          expected[k] = 0.7 * x0[k] + 0.3 * x0[3 * b + k];
        for (std::size_t i = 0; i < r.position.size(); i += 3)
          if (r.element[i / 9] == 0)
            {
              double d2 = 0;
              for (unsigned int k = 0; k < 3; ++k)
                d2 += (r.position[i + k] - expected[k]) *
                      (r.position[i + k] - expected[k]);
              best = std::min(best, std::sqrt(d2));
            }
        check_below("split point of edge 0" + std::to_string(b) +
                      " from the point at 0.3 of the edge [m]",
                    best,
                    1e-12);
      }
  }
  {
    // Shards, not needles (Render/Stretch limit): the four particles of
    // case 1-1-1-1 first seen, with the frames' history, after they flew
    // apart (every node 4 times as far from the centroid as in the
    // reference).  Each piece keeps its reference shape (the same extent
    // and volume, 1e-10) and stays closed; with the rule off (a limit of
    // 1e9) the pieces reach half-way to their neighbours, more than twice
    // the reference extent.
    const auto &c  = cases[0];
    auto        x1 = x0;
    P           centroid{{0, 0, 0}};
    for (unsigned int v = 0; v < 4; ++v)
      for (unsigned int k = 0; k < 3; ++k)
        centroid[k] += 0.25 * x0[3 * v + k];
    for (unsigned int v = 0; v < x0.size() / 3; ++v)
      for (unsigned int k = 0; k < 3; ++k)
        x1[3 * v + k] = centroid[k] + 4 * (x0[3 * v + k] - centroid[k]);
    auto extent = [](const Render::Reconstruction &r,
                     const unsigned int            owner) {
      double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
      for (std::size_t t = 0; t < r.owner.size(); ++t)
        if (r.owner[t] == owner)
          for (unsigned int i = 0; i < 9; ++i)
            {
              lo[i % 3] = std::min(lo[i % 3], r.position[9 * t + i]);
              hi[i % 3] = std::max(hi[i % 3], r.position[9 * t + i]);
            }
      return std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
    };
    const auto r0 = Render::reconstruct(mesh, x0, c.failed, c.particle);
    for (const double limit : {2., 1e9})
      {
        Render::ReconstructionHistory h;
        Render::ReconstructionOptions o;
        o.stretch_limit = limit;
        const auto r1 =
          Render::reconstruct(mesh, x1, c.failed, c.particle, &h, nullptr, o);
        double worst = 0, worst_volume = 0;
        bool   closed = true;
        for (unsigned int v = 0; v < 4; ++v)
          {
            const unsigned int ow = r0.n_fragments + v;
            worst        = std::max(worst, extent(r1, ow) / extent(r0, ow));
            worst_volume = std::max(worst_volume,
                                    std::abs(Render::enclosed_volume(r1, ow) /
                                               Render::enclosed_volume(r0, ow) -
                                             1));
            closed       = closed && Render::is_closed(r1, ow);
          }
        if (limit < 10)
          {
            AssertThrow(closed,
                        ExcMessage("stretch rule: a piece is not closed"));
            check_below(
              "stretch rule on: largest piece extent / its reference extent - 1",
              worst - 1,
              1e-10);
            check_below(
              "stretch rule on: piece volume / its reference volume - 1",
              worst_volume,
              1e-10);
          }
        else
          {
            deallog
              << "stretch rule off: largest piece extent / its reference extent > 2: "
              << (worst > 2 ? "yes" : "NO") << std::endl;
            AssertThrow(worst > 2,
                        ExcMessage(
                          "without the rule the pieces do not stretch"));
          }
      }
  }
  deallog << "OK" << std::endl;
}
