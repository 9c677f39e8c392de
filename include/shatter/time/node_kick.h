/**
 * @file
 * The kick and drift of one node (leapfrog): the update of the node pass,
 * inlined into its loops (the plain one, and the one that also writes the
 * particles' records for the pair loop).
 */
#ifndef shatter_time_node_kick_h
#define shatter_time_node_kick_h

#include <deal.II/base/function_parser.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <shatter/state/contact_interfaces.h>
#include <shatter/state/state.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

namespace shatter
{
  namespace Time
  {
    /** Sums of the node pass over the nodes. */
    struct NodeResult
    {
      /** Kinetic energy at t_n [J]. */
      double kinetic = 0;
      /** Gravitational potential energy -sum m g.(x_n - x_0) [J]. */
      double gravitational = 0;
      /**
       * Work done by the kinematic constraints in the kick at t_n [J]: the
       * part done at v_{n-1/2} (first half) and at v_{n+1/2} (second
       * half).  With the kinetic energy 1/2 m v_{n-1/2} . v_{n+1/2}, the
       * first half belongs to the energy balance at t_n and the second to
       * that at t_{n+1}.
       */
      double constraint_work_first  = 0;
      double constraint_work_second = 0;
      /** Linear momentum at t_n [kg m/s]. */
      double momentum[3] = {0, 0, 0};
      /** Total mass [kg]. */
      double mass = 0;
      /**
       * Force of the kinematic walls on the nodes over the kick [N]: three
       * components per (wall's plane p, body b, particle or not) at
       * 3 (2 (p n_bodies + b) + particle), the layout of
       * Contact::ContactSolver::interface_names(); empty if no wall acted.
       */
      std::vector<double> wall_force;

      void
      merge(const NodeResult &o)
      {
        if (!o.wall_force.empty())
          {
            if (wall_force.empty())
              wall_force = o.wall_force;
            else
              for (std::size_t k = 0; k < wall_force.size(); ++k)
                wall_force[k] += o.wall_force[k];
          }
        kinetic += o.kinetic;
        gravitational += o.gravitational;
        constraint_work_first += o.constraint_work_first;
        constraint_work_second += o.constraint_work_second;
        for (unsigned int d = 0; d < 3; ++d)
          momentum[d] += o.momentum[d];
        mass += o.mass;
      }
    };

    /** A kinematic rigid wall (Contact::RigidPlaneParameters). */
    struct KinematicWall
    {
      /** The scene's plane index (Scene/Rigid planes). */
      unsigned int plane;
      /** Point at t = 0 [m], unit normal out of the wall, velocity [m/s]. */
      double point[3], normal[3], velocity[3];
      double friction;
      /** Give mesh nodes back the momentum taken at impact (wave_time). */
      bool wave_release = false;
      /**
       * Elastic ground (Ground material): its P-wave impedance rho c_p
       * [kg/(m^2 s)] and the static stiffness per area of a layer of
       * thickness t on a rigid base, rho c_p^2 / t [Pa/m]; 0: a rigid wall.
       */
      double impedance = 0, layer_stiffness = 0;
    };

    /** The kinematic walls of a scene and what the node pass reports. */
    struct KinematicWalls
    {
      std::vector<KinematicWall> walls;
      /** Planes and bodies of the scene (the wall_force layout). */
      unsigned int n_planes = 0, n_bodies = 0;
      /** Per node: 1 if a particle (null: none). */
      const std::vector<std::uint8_t> *particle = nullptr;
      /**
       * Per node: the time a dilatational wave takes to cross the node's
       * share of the body behind the surface, V_i / (A_i c_p) [s]
       * (kinematic_wave_times()); empty: walls without memory (every
       * impact inelastic for the node, as a plain kinematic constraint).
       */
      std::vector<double> wave_time;
      /**
       * A ground material's contact areas: the boundary triangles of the
       * mesh at set-up, their vertices ordered so that the right-hand
       * normal points out of the body (kinematic_boundary_triangles()),
       * and per node a third of the sum of their area vectors in the
       * current configuration, 3 per node [m^2] (area_vectors(), before
       * each node pass); empty without a ground.
       */
      std::vector<std::array<unsigned int, 3>> ground_triangles;
      std::vector<double>                      area_vector;

      /** The area vectors of the ground triangles at positions @p x. */
      void
      area_vectors(const double *x, const unsigned int n_nodes);
    };

    /** The outward-ordered boundary triangles of the unfailed elements of
     *  @p state (KinematicWalls::ground_triangles). */
    std::vector<std::array<unsigned int, 3>>
    kinematic_boundary_triangles(const State::State &state);

    /**
     * The wave times of KinematicWalls for the nodes of @p state, the
     * dilatational wave speed @p c_p of each body: V_i / (A_i c_p) with V_i
     * the lumped volume and A_i a third of the area of the boundary
     * triangles around the node (of the unfailed elements); a node on no
     * boundary triangle (one an erosion will expose) gets V_i^(1/3) / (2
     * c_p), the same for a node of a cube's face.
     */
    std::vector<double>
    kinematic_wave_times(const State::State        &state,
                         const std::vector<double> &c_p);

    /**
     * The node update of one step from t_{n-1/2} to t_{n+1/2}: the force
     * (with gravity) consumed, the velocity kicked over the mean step and
     * constrained, the position drifted over the new step, and the node's
     * kinetic and gravitational energy, momentum and mass added to a
     * NodeResult.  Made once per pass (it sets the velocity functions'
     * time, which must not happen inside a threaded loop).
     */
    class NodeKick
    {
    public:
      /** @p velocity_functions: the prescribed velocities of the
       *  constraints (State::Setup::velocity_functions). */
      NodeKick(State::State &state,
               const std::vector<std::unique_ptr<dealii::FunctionParser<3>>>
                                          &velocity_functions,
               const dealii::Tensor<1, 3> &gravity,
               const double                dt_old,
               const double                dt_new,
               const double                t_half,
               const KinematicWalls       &walls)
        : nodes(state.nodes)
        , constraints(state.constraints)
        , velocity_functions(velocity_functions)
        , dt_avg(0.5 * (dt_old + dt_new))
        // Weight of v_{n+1/2} in the synchronous velocity v_n.
        , w(dt_avg > 0 ? 0.5 * dt_old / dt_avg : 0)
        , dt_new(dt_new)
        , t_n(t_half - 0.5 * dt_new)
        , g{gravity[0], gravity[1], gravity[2]}
        , walls(walls)
        , n_walls(dt_new > 0 ? walls.walls.size() : 0)
      {
        // The velocity functions keep their time: set it once, outside
        // the threaded loop.
        for (const auto &fn : velocity_functions)
          fn->set_time(t_half);
      }

      /** Update node @p i and add its sums to @p r (inlined into the
       * loops: a call per node costs more than the update). */
      DEAL_II_ALWAYS_INLINE void
      operator()(const unsigned int i, NodeResult &r) const
      {
        const double m    = nodes.mass[i];
        double      *fi   = nodes.force.data() + 3 * i;
        const double f[3] = {m * g[0] - fi[0],
                             m * g[1] - fi[1],
                             m * g[2] - fi[2]};
        // Consumed: the next element pass accumulates afresh.
        fi[0] = fi[1] = fi[2] = 0;
        double      *v        = &nodes.v[3 * i];
        const double v_old[3] = {v[0], v[1], v[2]};
        // One division per node (three were most of the pass).
        const double dt_m = dt_avg / m;
        double       v_new[3];
        for (unsigned int d = 0; d < 3; ++d)
          v_new[d] = v_old[d] + dt_m * f[d];

        const int c         = nodes.constraint[i];
        double    v_free[3] = {v_new[0], v_new[1], v_new[2]};
        if (c >= 0)
          {
            const auto &k = constraints[c];
            if (k.type == State::Constraint::Type::fixed)
              v_new[0] = v_new[1] = v_new[2] = 0;
            else if (k.type == State::Constraint::Type::slide)
              for (unsigned int j = 0; j < k.n_normals; ++j)
                {
                  const auto  &nj = k.normals[j];
                  const double vn =
                    v_new[0] * nj[0] + v_new[1] * nj[1] + v_new[2] * nj[2];
                  for (unsigned int d = 0; d < 3; ++d)
                    v_new[d] -= vn * nj[d];
                }
            else
              {
                const dealii::Point<3> x0(nodes.x0[3 * i],
                                          nodes.x0[3 * i + 1],
                                          nodes.x0[3 * i + 2]);
                const auto            &fn = *velocity_functions[k.function];
                for (unsigned int d = 0; d < 3; ++d)
                  v_new[d] = fn.value(x0, d);
              }
          }

        const bool walled =
          n_walls > 0 && kinematic_walls(i, m, v_old, v_new, r);

        double vn[3];
        for (unsigned int d = 0; d < 3; ++d)
          vn[d] = v_old[d] + w * (v_new[d] - v_old[d]);
        if (c >= 0 || walled)
          // Reaction R = m (v_new - v_free) / dt_avg acting over dt_avg on
          // a node moving at v_{n-1/2} for the first half of the kick and
          // at v_{n+1/2} for the second.
          for (unsigned int d = 0; d < 3; ++d)
            {
              r.constraint_work_first +=
                0.5 * m * (v_new[d] - v_free[d]) * v_old[d];
              r.constraint_work_second +=
                0.5 * m * (v_new[d] - v_free[d]) * v_new[d];
            }

        // Kinetic energy at t_n: 1/2 m v_{n-1/2} . v_{n+1/2}, the form that
        // leapfrog conserves exactly together with the (trapezoidal)
        // strain energy of a linear system; at the end of a run
        // (dt_new = 0) v_new is the synchronous v_n.
        double *x = &nodes.x[3 * i];
        for (unsigned int d = 0; d < 3; ++d)
          {
            r.kinetic +=
              0.5 * m * (dt_new > 0 ? v_old[d] : v_new[d]) * v_new[d];
            r.gravitational -= m * g[d] * (x[d] - nodes.x0[3 * i + d]);
            r.momentum[d] += m * vn[d];
            v[d] = v_new[d];
            x[d] += dt_new * v_new[d];
          }
        r.mass += m;
      }

    private:
      /**
       * Wall @p W's impulse on node @p i of mass @p m: the normal change
       * @p dvn of the kicked velocity @p v_new (to @p un_after relative to
       * the wall), the tangential relative velocity reduced by at most the
       * friction coefficient times @p dvn (Coulomb on the impulse: it
       * sticks when that suffices), and the force m dv / dt_avg added to
       * the wall's interface in @p r.
       */
      void
      apply_wall(const unsigned int   i,
                 const double         m,
                 const KinematicWall &W,
                 const double         dvn,
                 const double         un_after,
                 const bool           particle,
                 double (&v_new)[3],
                 NodeResult &r) const
      {
        double dv[3], vt[3], vt2 = 0;
        for (unsigned int d = 0; d < 3; ++d)
          {
            dv[d] = dvn * W.normal[d];
            vt[d] = v_new[d] + dv[d] - W.velocity[d] - un_after * W.normal[d];
            vt2 += vt[d] * vt[d];
          }
        if (vt2 > 0 && W.friction > 0)
          {
            const double vt_norm = std::sqrt(vt2);
            const double dvt = std::min(vt_norm, W.friction * dvn) / vt_norm;
            for (unsigned int d = 0; d < 3; ++d)
              dv[d] -= dvt * vt[d];
          }
        if (r.wall_force.empty())
          r.wall_force.assign(State::n_interface_values(walls.n_planes,
                                                        walls.n_bodies,
                                                        false),
                              0.);
        const unsigned int b = nodes.body.empty() ? 0 : nodes.body[i];
        double            *F = &r.wall_force[State::plane_interface(
          W.plane, b, particle, walls.n_bodies)];
        for (unsigned int d = 0; d < 3; ++d)
          {
            v_new[d] += dv[d];
            F[d] += m * dv[d] / dt_avg;
          }
      }

      /**
       * The kinematic walls on node @p i of mass @p m with the velocities
       * @p v_old before and @p v_new after the kick: a node that would end
       * the step behind a wall (or is behind it and approaching) gets the
       * normal velocity that puts it on the wall at t_{n+1} (relative to
       * the wall: -gap/dt, 0 when it is already behind), and its
       * tangential velocity is reduced by at most the friction coefficient
       * times that normal change (Coulomb on the impulse: it sticks when
       * that suffices).  The wall's force m dv / dt_avg goes to @p r. True
       * if a wall acted.
       *
       * With wave times (KinematicWalls::wave_time) and 'Wave release', a
       * wall gives a mesh node back the normal momentum it took in stopping
       * it (doc/theory.md section 8, wave release): stopping a lumped node
       * dead in one step is an inelastic collision of the node's mass,
       * which in the continuum the stress wave stops and, when the
       * unloading wave comes back, restarts.  So the wall holds what it
       * took while it holds the node and gives it back when the node
       * leaves, never more energy than it took in the contact (a passive
       * wall).  Once the holding force has stayed below a tenth of its
       * peak for a few wave times (a body come to rest), it keeps only
       * what that force stops within the wave time.
       * Particles keep the plain constraint.
       */
      bool
      kinematic_walls(const unsigned int i,
                      const double       m,
                      const double (&v_old)[3],
                      double (&v_new)[3],
                      NodeResult &r) const
      {
        const double *x        = &nodes.x[3 * i];
        bool          hit      = false;
        const bool    particle = walls.particle != nullptr &&
                              i < walls.particle->size() &&
                              (*walls.particle)[i];
        const bool memory_node = !walls.wave_time.empty() && !particle;
        for (unsigned int k = 0; k < n_walls; ++k)
          {
            const KinematicWall &W = walls.walls[k];
            if (W.impedance > 0)
              {
                hit = half_space(i, m, W, v_new, particle, r) || hit;
                continue;
              }
            const bool memory = memory_node && W.wave_release;
            double     gap = 0, vn = 0, un_old = 0;
            for (unsigned int d = 0; d < 3; ++d)
              {
                gap += (x[d] - W.point[d] - W.velocity[d] * t_n) * W.normal[d];
                vn += (v_new[d] - W.velocity[d]) * W.normal[d];
                un_old += (v_old[d] - W.velocity[d]) * W.normal[d];
              }
            const double target = -std::max(gap, 0.) / dt_new;
            const bool   on     = memory && nodes.wall_contact[i] == k + 1;
            const bool   acts   = vn < target;
            if (!acts && !on)
              continue;
            // The constraint's normal change, and the push back (memory).
            const double dvn  = acts ? target - vn : 0.;
            double       push = 0;
            if (memory)
              {
                double &held = nodes.wall_impulse[i];
                double &peak = nodes.wall_force_peak[i];
                double &env  = nodes.wall_force_envelope[i];
                double &E    = nodes.wall_energy[i];
                if (!on)
                  {
                    nodes.wall_contact[i] = k + 1;
                    held = peak = env = E = 0;
                  }
                // The momentum the wall takes in stopping the node: its
                // approach at the start of the kick (an impact may take
                // two kicks, the first landing the node on the wall); the
                // rest of dvn holds it against the internal force.
                const double stop =
                  acts ? m * std::max(target - un_old, 0.) : 0.;
                const double F_hold =
                  acts ? std::max(m * dvn - stop, 0.) / dt_avg : 0.;
                held += stop;
                peak = std::max(peak, F_hold);
                env =
                  std::max(F_hold,
                           env * std::exp(-dt_avg / (4 * walls.wave_time[i])));
                if (on && stop == 0)
                  {
                    // What the wall still owes: all of it when the node
                    // leaves.  While it holds the node it keeps all; once
                    // the holding force has stayed below a tenth of its
                    // peak for a few wave times (a body come to rest), only
                    // the momentum that force stops within tau, so that a
                    // body resting on the wall does not get its impact
                    // back when it lifts off much later.
                    const double owed =
                      !acts ? 0. :
                      env >= 0.1 * peak ?
                              held :
                              std::min(held, F_hold * walls.wave_time[i]);
                    if (acts)
                      held = owed;
                    else
                      {
                        push = held / m;
                        // Passive: the normal work of this kick,
                        // m/2 p (un_old + vn + p), may use up at most the
                        // energy taken, E.
                        const double bq   = 0.5 * m * (un_old + vn);
                        const double disc = bq * bq + 2 * m * E;
                        const double p_max =
                          E > 0 && disc >= 0 ?
                            std::max((-bq + std::sqrt(disc)) / m, 0.) :
                            0.;
                        push = std::min(push, p_max);
                      }
                  }
                E -= 0.5 * m * (dvn + push) * (un_old + vn + dvn + push);
                if (!acts)
                  {
                    nodes.wall_contact[i] = 0;
                    held = peak = env = E = 0;
                    if (push <= 0)
                      continue;
                  }
              }
            apply_wall(
              i, m, W, dvn + push, vn + dvn + push, particle, v_new, r);
            hit = true;
          }
        return hit;
      }

      /**
       * The elastic half-space of wall @p W on node @p i: with the gap g at
       * t_n and the kicked normal velocity u relative to the wall, a node
       * that would be in the ground at t_{n+1} gets the normal velocity u'
       * of m (u' - u) = dt_avg (k delta(u') - c u'), delta = -(g + dt u')
       * the depression at t_{n+1}, c = Z A the radiation dashpot and k = A
       * rho c_p^2 / t the layer's static stiffness (backward Euler: stable
       * for any step), if the
       * traction is compressive; Coulomb friction on that impulse.
       */
      bool
      half_space(const unsigned int   i,
                 const double         m,
                 const KinematicWall &W,
                 double (&v_new)[3],
                 const bool  particle,
                 NodeResult &r) const
      {
        const double *x   = &nodes.x[3 * i];
        double        gap = 0, vn = 0;
        for (unsigned int d = 0; d < 3; ++d)
          {
            gap += (x[d] - W.point[d] - W.velocity[d] * t_n) * W.normal[d];
            vn += (v_new[d] - W.velocity[d]) * W.normal[d];
          }
        if (gap + dt_new * vn >= 0)
          return false;
        // The node's share of the surface facing the ground (its area
        // vector's projection, at least a tenth of its magnitude so that no
        // node meets the ground without a traction); a particle or a node
        // no boundary triangle had at set-up: the section of a sphere of
        // its volume, pi (3 V / 4 pi)^(2/3).
        const double *a = &walls.area_vector[3 * i];
        const double  an =
          -(a[0] * W.normal[0] + a[1] * W.normal[1] + a[2] * W.normal[2]);
        const double aa = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
        const double A =
          !particle && aa > 0 ?
            std::max(an, 0.1 * aa) :
            1.2090 * std::cbrt(nodes.lumped_volume[i] * nodes.lumped_volume[i]);
        const double k = W.layer_stiffness * A, c = W.impedance * A;
        const double u =
          (m * vn - dt_avg * k * gap) / (m + dt_avg * (k * dt_new + c));
        const double dvn = u - vn;
        if (!(dvn > 0))
          return false;
        apply_wall(i, m, W, dvn, u, particle, v_new, r);
        return true;
      }

      State::Nodes                         &nodes;
      const std::vector<State::Constraint> &constraints;
      const std::vector<std::unique_ptr<dealii::FunctionParser<3>>>
                           &velocity_functions;
      const double          dt_avg, w, dt_new, t_n;
      const double          g[3];
      const KinematicWalls &walls;
      const unsigned int    n_walls;
    };
  } // namespace Time
} // namespace shatter

#endif
