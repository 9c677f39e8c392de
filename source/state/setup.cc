#include <deal.II/base/bounding_box.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_simplex_p.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_fe.h>

#include <deal.II/grid/grid_tools.h>

#include <shatter/base/exceptions.h>
#include <shatter/state/setup.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <map>
#include <random>
#include <set>
#include <sstream>

using namespace dealii;

namespace shatter
{
  namespace State
  {
    namespace
    {
      /** Interleave the bits of the position in @p box (21 bits a axis). */
      std::uint64_t
      morton_key(const Point<3> &p, const BoundingBox<3> &box)
      {
        std::uint64_t key = 0;
        std::uint64_t q[3];
        for (unsigned int d = 0; d < 3; ++d)
          {
            const double l = box.upper_bound(d) - box.lower_bound(d);
            const double u = l > 0 ? (p[d] - box.lower_bound(d)) / l : 0;
            q[d] = static_cast<std::uint64_t>(std::clamp(u, 0.0, 1.0) *
                                              ((1u << 21) - 1));
          }
        for (unsigned int b = 0; b < 21; ++b)
          for (unsigned int d = 0; d < 3; ++d)
            key |= ((q[d] >> b) & 1u) << (3 * b + d);
        return key;
      }

      /**
       * Cut the (Morton-ordered) cells into blocks of block_size, colour the
       * blocks so that blocks of one colour share no node, and reorder the
       * cells by colour (blocks keep their inner order).  Fills the body's
       * block and colour offsets, counted from @p first_element.
       */
      void
      colour_blocks(
        std::vector<typename Triangulation<3>::active_cell_iterator> &cells,
        Body                                                         &body,
        const unsigned int first_element)
      {
        constexpr unsigned int block_size = 512;
        const unsigned int     n_blocks =
          (cells.size() + block_size - 1) / block_size;
        const unsigned int n_nodes = body.node_end - body.node_begin;

        // Blocks touching each node (CSR).
        std::vector<std::vector<unsigned int>> node_blocks(n_nodes);
        for (unsigned int c = 0; c < cells.size(); ++c)
          for (unsigned int a = 0; a < 4; ++a)
            {
              auto &list =
                node_blocks[body.vertex_to_node[cells[c]->vertex_index(a)] -
                            body.node_begin];
              if (list.empty() || list.back() != c / block_size)
                list.push_back(c / block_size);
            }
        // Greedy colouring of the block graph, in Morton order.
        std::vector<int> colour(n_blocks, -1);
        int              n_colours = 0;
        for (unsigned int b = 0; b < n_blocks; ++b)
          {
            std::vector<bool> taken(n_colours + 1, false);
            for (unsigned int c = b * block_size;
                 c < std::min<std::size_t>(cells.size(), (b + 1) * block_size);
                 ++c)
              for (unsigned int a = 0; a < 4; ++a)
                for (const auto other :
                     node_blocks[body
                                   .vertex_to_node[cells[c]->vertex_index(a)] -
                                 body.node_begin])
                  if (other != b && colour[other] >= 0)
                    taken[colour[other]] = true;
            int k = 0;
            while (taken[k])
              ++k;
            colour[b] = k;
            n_colours = std::max(n_colours, k + 1);
          }
        // Reorder the cells by colour.
        std::vector<typename Triangulation<3>::active_cell_iterator> sorted;
        sorted.reserve(cells.size());
        body.block_offsets  = {first_element};
        body.colour_offsets = {0};
        for (int k = 0; k < n_colours; ++k)
          {
            for (unsigned int b = 0; b < n_blocks; ++b)
              if (colour[b] == k)
                {
                  for (unsigned int c = b * block_size;
                       c < std::min<std::size_t>(cells.size(),
                                                 (b + 1) * block_size);
                       ++c)
                    sorted.push_back(cells[c]);
                  body.block_offsets.push_back(first_element + sorted.size());
                }
            body.colour_offsets.push_back(body.block_offsets.size() - 1);
          }
        cells.swap(sorted);
      }

      /** Reference data of one body from FEValues. */
      void
      add_body(const Scene::BodyParameters        &p,
               const Material::MaterialParameters &material,
               const std::string                  &input_name,
               Body                               &body,
               State                              &state,
               std::vector<std::string>           &warnings)
      {
        const std::string where = input_name + ": Body " + p.name + "/Mesh";
        body.tria               = std::make_unique<Triangulation<3>>();
        Mesh::create_mesh(p.mesh, *body.tria, where, warnings, &body.volume);
        Triangulation<3> &tria = *body.tria;

        // Placement: rotate about the mesh origin, then translate.
        if (p.rotation_angle != 0)
          GridTools::rotate(p.rotation_axis / p.rotation_axis.norm(),
                            p.rotation_angle,
                            tria);
        if (p.translation.norm() != 0)
          GridTools::shift(p.translation, tria);

        Nodes    &nodes    = state.nodes;
        Elements &elements = state.elements;

        // Nodes: the used vertices, in Morton (Z-curve) order of their
        // positions, so that the nodes of neighbouring elements are close in
        // memory (the element pass gathers them, the node pass gathers the
        // element forces).
        const auto               &used = tria.get_used_vertices();
        const auto               &vert = tria.get_vertices();
        std::vector<unsigned int> vertices;
        for (unsigned int i = 0; i < tria.n_vertices(); ++i)
          if (used[i])
            vertices.push_back(i);
        const BoundingBox<3> box(
          std::vector<Point<3>>(vert.begin(), vert.end()));
        std::vector<std::uint64_t> key(tria.n_vertices());
        for (const auto i : vertices)
          key[i] = morton_key(vert[i], box);
        std::stable_sort(vertices.begin(),
                         vertices.end(),
                         [&](const unsigned int a, const unsigned int b) {
                           return key[a] < key[b];
                         });
        body.node_begin = nodes.n;
        body.vertex_to_node.assign(tria.n_vertices(),
                                   numbers::invalid_unsigned_int);
        for (const auto i : vertices)
          {
            body.vertex_to_node[i] = nodes.n++;
            for (unsigned int d = 0; d < 3; ++d)
              nodes.x0.push_back(vert[i][d]);
          }
        body.node_end = nodes.n;
        nodes.mass.resize(nodes.n, 0.);
        nodes.lumped_volume.resize(nodes.n, 0.);

        // Elements in Morton order of their centres as well.
        std::vector<typename Triangulation<3>::active_cell_iterator> cells;
        std::vector<std::uint64_t> cell_key(tria.n_active_cells());
        for (const auto &cell : tria.active_cell_iterators())
          {
            cells.push_back(cell);
            cell_key[cell->active_cell_index()] =
              morton_key(cell->center(), box);
          }
        std::stable_sort(cells.begin(),
                         cells.end(),
                         [&](const auto &a, const auto &b) {
                           return cell_key[a->active_cell_index()] <
                                  cell_key[b->active_cell_index()];
                         });
        body.cell_to_element.assign(tria.n_active_cells(), 0);
        colour_blocks(cells, body, elements.n);

        // Reference gradients, volume, lumped mass, by FEValues.
        const FE_SimplexP<3>   fe(1);
        const MappingFE<3>     mapping(fe);
        const QGaussSimplex<3> quadrature(1);
        FEValues<3>            fe_values(mapping,
                              fe,
                              quadrature,
                              update_gradients | update_JxW_values);
        body.element_begin = elements.n;
        const double rho   = material.density;
        for (const auto &cell : cells)
          {
            fe_values.reinit(cell);
            std::array<unsigned int, 4> n;
            for (unsigned int a = 0; a < 4; ++a)
              n[a] = body.vertex_to_node[cell->vertex_index(a)];

            // Signed volume from the vertices: catches inverted and
            // degenerate cells of a mesh file before FEValues hides them.
            const Tensor<1, 3> e1      = cell->vertex(1) - cell->vertex(0);
            const Tensor<1, 3> e2      = cell->vertex(2) - cell->vertex(0);
            const Tensor<1, 3> e3      = cell->vertex(3) - cell->vertex(0);
            const double signed_volume = e1 * cross_product_3d(e2, e3) / 6;
            const double scale   = std::max({e1.norm(), e2.norm(), e3.norm()});
            const unsigned int c = cell->active_cell_index();
            // A placement far away leaves no digits for the cell: blame it,
            // not the mesh.
            if (!(signed_volume > 1e-12 * scale * scale * scale) &&
                p.translation.norm() > 1e6 * std::max(scale, 1e-300))
              {
                std::ostringstream t, h;
                t << std::setprecision(3) << p.translation.norm();
                h << std::setprecision(3) << scale;
                throw ExcInput(
                  input_name + ": Body " + p.name + "/Translation: " + t.str() +
                  " m moves the mesh so far that its cells (" + h.str() +
                  " m) are lost in the round-off of the coordinates (cell " +
                  std::to_string(c) +
                  " became degenerate); accepted: a translation of at most "
                  "about 1e6 times the element size");
              }
            AssertThrow(
              signed_volume > 1e-12 * scale * scale * scale,
              ExcInput(where + ": cell " + std::to_string(c) + " at " +
                       Utilities::to_string(cell->center()[0]) + ", " +
                       Utilities::to_string(cell->center()[1]) + ", " +
                       Utilities::to_string(cell->center()[2]) +
                       (signed_volume < 0 ? " is inverted (negative volume " :
                                            " is degenerate (volume ") +
                       Utilities::to_string(signed_volume) +
                       " m^3); fix the mesh"));

            double jxw = 0;
            for (unsigned int q = 0; q < quadrature.size(); ++q)
              jxw += fe_values.JxW(q);
            // The element kernel computes gradients from the vertex
            // positions (cross products of edges); check that it agrees
            // with deal.II's FE_SimplexP numbering and FEValues.
            const Tensor<1, 3> c1 =
              cross_product_3d(e2, e3) / (6 * signed_volume);
            AssertThrow((fe_values.shape_grad(1, 0) - c1).norm() <=
                            1e-8 * c1.norm() &&
                          std::abs(jxw - signed_volume) <= 1e-8 * jxw,
                        ExcInternalError());
            // Volume and lumped masses (int N_a = V/4 on the linear
            // tetrahedron) from the vertices, not from FEValues' JxW: the
            // latter differed in the last bit between 1 and 2 threads for
            // some cells, and the run with them.
            const double volume = signed_volume;
            for (unsigned int a = 0; a < 4; ++a)
              {
                nodes.mass[n[a]] += rho * volume / 4;
                nodes.lumped_volume[n[a]] += volume / 4;
                const Tensor<1, 3> g = fe_values.shape_grad(a, 0);
                for (unsigned int d = 0; d < 3; ++d)
                  elements.grad0.push_back(g[d]);
              }
            body.cell_to_element[c] = elements.n;
            elements.nodes.push_back(n);
            elements.volume0.push_back(volume);
            elements.inverse_six_volume0.push_back(1 / (6 * volume));
            ++elements.n;
          }
        body.element_end = elements.n;
      }

      /** Nodes selected by a boundary condition. */
      std::vector<unsigned int>
      select_nodes(const Scene::BoundaryConditionParameters &bc,
                   const Body                               &body,
                   const Nodes                              &nodes)
      {
        using Selector = Scene::BoundaryConditionParameters::Selector;
        std::set<unsigned int> selected;
        if (bc.selector == Selector::boundary_id)
          {
            const std::set<unsigned int> ids(bc.boundary_ids.begin(),
                                             bc.boundary_ids.end());
            for (const auto &cell : body.tria->active_cell_iterators())
              for (const auto f : cell->face_indices())
                if (cell->face(f)->at_boundary() &&
                    ids.count(cell->face(f)->boundary_id()))
                  for (const auto v : cell->face(f)->vertex_indices())
                    selected.insert(
                      body.vertex_to_node[cell->face(f)->vertex_index(v)]);
          }
        else
          for (unsigned int i = body.node_begin; i < body.node_end; ++i)
            {
              const Point<3> x(nodes.x0[3 * i],
                               nodes.x0[3 * i + 1],
                               nodes.x0[3 * i + 2]);
              bool           take = bc.selector == Selector::all;
              if (bc.selector == Selector::box)
                {
                  take = true;
                  for (unsigned int d = 0; d < 3; ++d)
                    take = take && x[d] >= bc.box_lower[d] &&
                           x[d] <= bc.box_upper[d];
                }
              else if (bc.selector == Selector::plane)
                take =
                  std::abs((x - bc.plane_point) * bc.normal) <= bc.tolerance;
              if (take)
                selected.insert(i);
            }
        return {selected.begin(), selected.end()};
      }

      /** Weibull strengths of a brittle body's elements: median 'Tensile
       *  strength', modulus m_w, drawn in element order from the seeded
       *  generator; infinite for a spall-only material. */
      void
      draw_strengths(const Material::MaterialParameters &m,
                     const Body                         &body,
                     Elements                           &elements)
      {
        std::mt19937_64 random(m.brittle_parameters.seed);
        std::uniform_real_distribution<double> uniform(0., 1.);
        const auto                            &b = m.brittle_parameters;
        for (unsigned int e = body.element_begin; e < body.element_end; ++e)
          {
            elements.temperature[e] = m.thermal_parameters.initial_temperature;
            // At T_0 = T_r and eps_p = 0 the flow stress is A.
            elements.yield_stress[e] = m.johnson_cook.A;
            if (m.brittle && !(b.tensile_strength > 0))
              // Spall only: no principal-stress criterion.
              elements.strength[e] = std::numeric_limits<double>::infinity();
            else if (m.brittle)
              {
                if (b.weibull_modulus > 0)
                  {
                    // Weakest link: the median of an element of volume V_e
                    // is sigma_t (V_0 / V_e)^(1/m_w).
                    const double u = std::max(uniform(random), 1e-300);
                    const double size =
                      b.weibull_volume > 0 ?
                        std::pow(b.weibull_volume / elements.volume0[e],
                                 1 / b.weibull_modulus) :
                        1.;
                    elements.strength[e] = b.tensile_strength * size *
                                           std::pow(-std::log(u) / std::log(2.),
                                                    1 / b.weibull_modulus);
                  }
                else
                  elements.strength[e] = b.tensile_strength;
              }
          }
      }

      /** State of the hydrodynamic model and of the crack band, only if a
       *  material uses them. */
      void
      allocate_material_state(const Scene::SceneParameters &scene,
                              const Setup                  &setup,
                              Elements                     &elements)
      {
        bool hydro = false, cracking = false, viscous = false;
        for (const auto &body : setup.bodies)
          {
            const auto &m = scene.materials[body.material];
            hydro         = hydro || m.hydrodynamic();
            cracking      = cracking || m.cracking();
            viscous       = viscous || (m.hydrodynamic() && m.viscosity);
          }
        if (!hydro)
          return;
        const unsigned int n = elements.n;
        elements.deviator.assign(6 * n, 0.);
        elements.pressure.assign(n, 0.);
        elements.energy.assign(n, 0.);
        elements.plastic_strain.assign(n, 0.);
        elements.yield_stress.assign(n, 0.);
        elements.plastic_rate.assign(n, 0.);
        elements.temperature.assign(n, 0.);
        elements.stored_energy.assign(n, 0.);
        elements.damage.assign(n, 0.);
        elements.fracture.assign(n, 0.);
        elements.strength.assign(n, std::numeric_limits<double>::max());
        elements.failed.assign(n, 0);
        elements.jacobian_eos.assign(n, 1.);
        if (viscous)
          elements.viscous_pressure.assign(n, 0.);
        for (const auto &body : setup.bodies)
          draw_strengths(scene.materials[body.material], body, elements);
        if (cracking)
          {
            elements.crack_damage.assign(n, 0.);
            elements.crack_kappa.assign(n, 0.);
            elements.crack_strain.assign(n, 0.);
            elements.crack_rate.assign(n, 0.);
            elements.crack_energy.assign(n, 0.);
            elements.crack_normal.assign(3 * n, 0.);
            elements.cracked.assign(n, 0);
          }
      }

      /** Bodies that start as particles: all their elements failed. */
      void
      start_as_particles(const Scene::SceneParameters &scene,
                         Setup                        &setup,
                         Elements                     &elements)
      {
        for (unsigned int b = 0; b < setup.bodies.size(); ++b)
          if (scene.bodies[b].start_as_particles)
            {
              auto &body     = setup.bodies[b];
              body.particles = true;
              if (elements.failed.empty())
                elements.failed.assign(elements.n, 0);
              for (unsigned int e = body.element_begin; e < body.element_end;
                   ++e)
                elements.failed[e] = 1;
            }
      }

      /** Averaged nodal pressure: the bodies that use it and their nodal
       *  reference volumes. */
      void
      nodal_pressure_volumes(const Scene::SceneParameters &scene,
                             Setup                        &setup,
                             State                        &state)
      {
        bool nodal_pressure = false;
        for (unsigned int b = 0; b < setup.bodies.size(); ++b)
          {
            auto       &body = setup.bodies[b];
            const auto &f    = scene.bodies[b].element_formulation;
            const auto &m    = scene.materials[body.material];
            body.nodal_pressure =
              !body.particles && m.hydrodynamic() &&
              (f == "nodal-pressure" || (f == "auto" && m.plasticity));
            nodal_pressure = nodal_pressure || body.nodal_pressure;
          }
        if (!nodal_pressure)
          return;
        Nodes          &nodes    = state.nodes;
        const Elements &elements = state.elements;
        nodes.volume0.assign(nodes.n, 0.);
        nodes.volume_ratio.assign(nodes.n, 1.);
        nodes.average_changed.assign(nodes.n, 0);
        for (const auto &body : setup.bodies)
          if (body.nodal_pressure)
            for (unsigned int e = body.element_begin; e < body.element_end; ++e)
              for (const auto i : elements.nodes[e])
                nodes.volume0[i] += 0.25 * elements.volume0[e];
      }

      /** Node -> element slots (CSR). */
      void
      node_slots(const Elements &elements, Nodes &nodes)
      {
        nodes.slot_offset.assign(nodes.n + 1, 0);
        for (const auto &n : elements.nodes)
          for (const auto i : n)
            ++nodes.slot_offset[i + 1];
        for (unsigned int i = 0; i < nodes.n; ++i)
          nodes.slot_offset[i + 1] += nodes.slot_offset[i];
        nodes.slots.resize(4 * elements.n);
        std::vector<unsigned int> fill(nodes.slot_offset.begin(),
                                       nodes.slot_offset.end() - 1);
        for (unsigned int e = 0; e < elements.n; ++e)
          for (unsigned int a = 0; a < 4; ++a)
            nodes.slots[fill[elements.nodes[e][a]]++] = 4 * e + a;
      }

      /**
       * The initial velocity field of body @p p ("vx; vy; vz" in x, y, z),
       * parsed and checked at the body's first node @p x0: a syntax error
       * or a non-finite value names the entry.
       */
      std::unique_ptr<FunctionParser<3>>
      initial_velocity_function(const Scene::BodyParameters &p,
                                const Point<3>              &x0,
                                const std::string           &input_name)
      {
        const std::string where = input_name + ": Body " + p.name +
                                  "/Initial velocity '" +
                                  p.velocity_expression + "': ";
        auto f = std::make_unique<FunctionParser<3>>(3);
        try
          {
            f->initialize("x,y,z",
                          Utilities::split_string_list(p.velocity_expression,
                                                       ';'),
                          {});
            for (unsigned int c = 0; c < 3; ++c)
              f->value(x0, c);
          }
        catch (const std::exception &e)
          {
            throw ExcInput(where + message_of(e) +
                           "; accepted: three numbers \"vx, vy, vz\" [m/s] or "
                           "three expressions \"vx; vy; vz\" in x, y, z [m]");
          }
        return f;
      }

      /** Initial velocity: v0(x) + omega x (x - x_c) per body. */
      void
      initial_velocities(const Scene::SceneParameters &scene,
                         const Setup                  &setup,
                         Nodes                        &nodes,
                         const std::string            &input_name)
      {
        for (unsigned int b = 0; b < setup.bodies.size(); ++b)
          {
            const Body &body = setup.bodies[b];
            const auto &p    = scene.bodies[b];
            if (body.node_begin == body.node_end)
              continue;
            Tensor<1, 3> xc;
            double       m = 0;
            for (unsigned int i = body.node_begin; i < body.node_end; ++i)
              {
                for (unsigned int d = 0; d < 3; ++d)
                  xc[d] += nodes.mass[i] * nodes.x0[3 * i + d];
                m += nodes.mass[i];
              }
            xc /= m;
            const auto x_of = [&](const unsigned int i) {
              return Point<3>(nodes.x0[3 * i],
                              nodes.x0[3 * i + 1],
                              nodes.x0[3 * i + 2]);
            };
            const std::unique_ptr<FunctionParser<3>> field =
              p.velocity_expression.empty() ?
                nullptr :
                initial_velocity_function(p, x_of(body.node_begin), input_name);
            for (unsigned int i = body.node_begin; i < body.node_end; ++i)
              {
                const Point<3>     x = x_of(i);
                const Tensor<1, 3> r(
                  {x[0] - xc[0], x[1] - xc[1], x[2] - xc[2]});
                Tensor<1, 3> v =
                  p.velocity + cross_product_3d(p.angular_velocity, r);
                if (field)
                  for (unsigned int d = 0; d < 3; ++d)
                    {
                      const double vd = field->value(x, d);
                      AssertThrow(
                        std::isfinite(vd),
                        ExcInput(input_name + ": Body " + p.name +
                                 "/Initial velocity '" + p.velocity_expression +
                                 "': component " + std::to_string(d + 1) +
                                 " is " + std::to_string(vd) + " at (" +
                                 std::to_string(x[0]) + ", " +
                                 std::to_string(x[1]) + ", " +
                                 std::to_string(x[2]) +
                                 "); accepted: finite velocities [m/s]"));
                      v[d] += vd;
                    }
                for (unsigned int d = 0; d < 3; ++d)
                  nodes.v[3 * i + d] = v[d];
              }
          }
      }

      /**
       * The prescribed velocity of a boundary condition, parsed and
       * evaluated once: muparser parses at the first evaluation, so a
       * syntax error came as "internal error: Parsing Error at Column 2"
       * and 1/0 as a blown-up time step.  Evaluated at t = 0 at the first
       * node the condition selects (@p x0).
       */
      std::unique_ptr<FunctionParser<3>>
      velocity_function(const Scene::BoundaryConditionParameters &bc,
                        const Point<3>                           &x0,
                        const std::string                        &input_name)
      {
        auto f = std::make_unique<FunctionParser<3>>(3);
        try
          {
            f->initialize("x,y,z,t",
                          Utilities::split_string_list(bc.velocity, ';'),
                          {},
                          true);
          }
        catch (const std::exception &e)
          {
            throw ExcInput(input_name + ": Boundary condition " + bc.name +
                           "/Velocity: " + message_of(e));
          }
        for (unsigned int c = 0; c < 3; ++c)
          {
            double value = 0;
            try
              {
                f->set_time(0);
                value = f->value(x0, c);
              }
            catch (const std::exception &e)
              {
                throw ExcInput(input_name + ": Boundary condition " + bc.name +
                               "/Velocity '" + bc.velocity +
                               "': " + message_of(e) +
                               "; accepted: three expressions \"vx; vy; vz\" "
                               "in x, y, z, t");
              }
            if (!std::isfinite(value))
              throw ExcInput(
                input_name + ": Boundary condition " + bc.name + "/Velocity '" +
                bc.velocity + "': component " + std::to_string(c + 1) + " is " +
                std::to_string(value) + " at t = 0 at (" +
                std::to_string(x0[0]) + ", " + std::to_string(x0[1]) + ", " +
                std::to_string(x0[2]) + "); accepted: finite velocities [m/s]");
          }
        return f;
      }

      /**
       * The constraint of node @p i from the boundary conditions @p bcs
       * that select it: a prescribed velocity (one condition at most;
       * fixed wins over rollers), or a slide along the rollers' normals
       * (made orthonormal; three of them fix the node).
       */
      Constraint
      combine_conditions(const Scene::SceneParameters    &scene,
                         const std::vector<unsigned int> &bcs,
                         const std::vector<unsigned int> &bc_function,
                         const Nodes                     &nodes,
                         const unsigned int               i,
                         const std::string               &input_name)
      {
        using Type = Scene::BoundaryConditionParameters::Type;
        Constraint c;
        c.type = Constraint::Type::slide;
        std::string owner; // the boundary condition that prescribes v
        std::vector<Tensor<1, 3>> normals;
        for (const auto k : bcs)
          {
            const auto &bc = scene.boundary_conditions[k];
            if (bc.type == Type::velocity || bc.type == Type::fixed)
              {
                AssertThrow(
                  owner.empty() || (bc.type == Type::fixed &&
                                    c.type == Constraint::Type::fixed),
                  ExcInput(input_name + ": node at " +
                           Utilities::to_string(nodes.x0[3 * i]) + ", " +
                           Utilities::to_string(nodes.x0[3 * i + 1]) + ", " +
                           Utilities::to_string(nodes.x0[3 * i + 2]) +
                           " is selected by the boundary conditions " + owner +
                           " and " + bc.name +
                           ", which prescribe different velocities; "
                           "make their selections disjoint"));
                owner      = bc.name;
                c.type     = bc.type == Type::fixed ? Constraint::Type::fixed :
                                                      Constraint::Type::velocity;
                c.function = bc_function[k];
              }
            else
              {
                // Gram-Schmidt against the normals so far.
                Tensor<1, 3> n = bc.normal;
                for (const auto &m : normals)
                  n -= (n * m) * m;
                if (n.norm() > 1e-6)
                  normals.push_back(n / n.norm());
              }
          }
        if (c.type == Constraint::Type::slide)
          {
            if (normals.size() == 3)
              c.type = Constraint::Type::fixed;
            else
              {
                c.n_normals = normals.size();
                for (unsigned int k = 0; k < normals.size(); ++k)
                  for (unsigned int d = 0; d < 3; ++d)
                    c.normals[k][d] = normals[k][d];
              }
          }
        else if (c.type == Constraint::Type::velocity && !normals.empty())
          throw ExcInput(input_name + ": boundary condition " + owner +
                         " prescribes the velocity of nodes that a roller "
                         "condition also constrains; make their selections "
                         "disjoint");
        return c;
      }

      /** Constraints: each node gets the combination of all boundary
       *  conditions that select it (a node on the edge of two roller faces
       *  slides along the edge; fixed wins over rollers); nodes with the
       *  same combination share one record. */
      void
      build_constraints(const Scene::SceneParameters &scene,
                        const std::string            &input_name,
                        Setup                        &setup,
                        State                        &state)
      {
        using Type = Scene::BoundaryConditionParameters::Type;
        Nodes                                 &nodes = state.nodes;
        std::vector<std::vector<unsigned int>> node_bcs(nodes.n);
        std::vector<unsigned int> bc_function(scene.boundary_conditions.size(),
                                              numbers::invalid_unsigned_int);
        for (unsigned int k = 0; k < scene.boundary_conditions.size(); ++k)
          {
            const auto  &bc = scene.boundary_conditions[k];
            unsigned int b  = 0;
            while (setup.bodies[b].name != bc.body)
              ++b;
            const auto selected = select_nodes(bc, setup.bodies[b], nodes);
            AssertThrow(!selected.empty(),
                        ExcInput(input_name + ": Boundary condition " +
                                 bc.name + " selects no node of body " +
                                 bc.body + "; check its Selector entries"));
            for (const auto i : selected)
              node_bcs[i].push_back(k);
            if (bc.type == Type::velocity)
              {
                const unsigned int i0 = selected.front();
                const Point<3>     x0(nodes.x0[3 * i0],
                                  nodes.x0[3 * i0 + 1],
                                  nodes.x0[3 * i0 + 2]);
                bc_function[k] = setup.velocity_functions.size();
                setup.velocity_functions.push_back(
                  velocity_function(bc, x0, input_name));
              }
          }
        std::map<std::vector<unsigned int>, int> records;
        for (unsigned int i = 0; i < nodes.n; ++i)
          {
            if (node_bcs[i].empty())
              continue;
            const auto it = records.find(node_bcs[i]);
            if (it != records.end())
              {
                nodes.constraint[i] = it->second;
                continue;
              }
            const int index      = state.constraints.size();
            records[node_bcs[i]] = index;
            state.constraints.push_back(combine_conditions(
              scene, node_bcs[i], bc_function, nodes, i, input_name));
            nodes.constraint[i] = index;
          }
      }
    } // namespace

    void
    build(const Scene::SceneParameters &scene,
          const std::string            &input_name,
          State                        &state,
          Setup                        &setup)
    {
      state = State();
      setup.bodies.clear();
      setup.velocity_functions.clear();
      setup.bodies.resize(scene.bodies.size());

      for (unsigned int b = 0; b < scene.bodies.size(); ++b)
        {
          Body &body    = setup.bodies[b];
          body.name     = scene.bodies[b].name;
          body.material = scene.material_index(scene.bodies[b].material);
          add_body(scene.bodies[b],
                   scene.materials[body.material],
                   input_name,
                   body,
                   state,
                   setup.warnings);
          state.nodes.body.resize(state.nodes.n);
          for (unsigned int i = body.node_begin; i < body.node_end; ++i)
            state.nodes.body[i] = b;
          state.elements.body.resize(state.elements.n, b);
        }

      Nodes    &nodes    = state.nodes;
      Elements &elements = state.elements;
      nodes.x            = nodes.x0;
      nodes.v.assign(3 * nodes.n, 0.);
      nodes.constraint.assign(nodes.n, -1);
      elements.stress.assign(6 * elements.n, 0.);
      elements.jacobian.assign(elements.n, 1.);
      nodes.force.assign(3 * nodes.n, 0.);

      allocate_material_state(scene, setup, elements);
      start_as_particles(scene, setup, elements);
      nodal_pressure_volumes(scene, setup, state);

      for (unsigned int i = 0; i < nodes.n; ++i)
        AssertThrow(nodes.mass[i] > 0,
                    ExcInput(input_name + ": body " +
                             setup.bodies[nodes.body[i]].name + ": node " +
                             std::to_string(i) + " belongs to no element"));

      node_slots(elements, nodes);
      initial_velocities(scene, setup, nodes, input_name);
      build_constraints(scene, input_name, setup, state);
      setup.quality = mesh_quality(state);
    }

    MeshQuality
    mesh_quality(const State &state)
    {
      const Nodes    &nodes    = state.nodes;
      const Elements &elements = state.elements;
      MeshQuality     q;
      q.cells              = elements.n;
      q.vertices           = nodes.n;
      q.min_edge           = std::numeric_limits<double>::max();
      q.max_edge           = 0;
      q.min_dihedral_angle = 180;
      for (unsigned int e = 0; e < elements.n; ++e)
        {
          const auto &n = elements.nodes[e];
          for (unsigned int a = 0; a < 4; ++a)
            for (unsigned int b = a + 1; b < 4; ++b)
              {
                double l2 = 0;
                for (unsigned int d = 0; d < 3; ++d)
                  l2 +=
                    std::pow(nodes.x0[3 * n[a] + d] - nodes.x0[3 * n[b] + d],
                             2);
                q.min_edge = std::min(q.min_edge, std::sqrt(l2));
                q.max_edge = std::max(q.max_edge, std::sqrt(l2));
                // The gradient of N_a is normal to the face opposite a:
                // the dihedral angle at the edge shared by the faces
                // opposite a and b is pi - angle(grad N_a, grad N_b).
                const double *ga = &elements.grad0[12 * e + 3 * a];
                const double *gb = &elements.grad0[12 * e + 3 * b];
                const double  dot =
                  ga[0] * gb[0] + ga[1] * gb[1] + ga[2] * gb[2];
                const double na =
                  std::sqrt(ga[0] * ga[0] + ga[1] * ga[1] + ga[2] * ga[2]);
                const double nb =
                  std::sqrt(gb[0] * gb[0] + gb[1] * gb[1] + gb[2] * gb[2]);
                const double angle =
                  180 -
                  std::acos(std::clamp(dot / (na * nb), -1., 1.)) * 180 / M_PI;
                if (angle < q.min_dihedral_angle)
                  {
                    q.min_dihedral_angle   = angle;
                    q.min_dihedral_element = e;
                  }
              }
        }
      return q;
    }
    std::vector<int>
    face_neighbours(const Elements &el)
    {
      std::vector<std::pair<std::array<unsigned int, 3>, unsigned int>> faces(
        4 * el.n);
      for (unsigned int e = 0; e < el.n; ++e)
        for (unsigned int f = 0; f < 4; ++f)
          {
            std::array<unsigned int, 3> k;
            unsigned int                j = 0;
            for (unsigned int a = 0; a < 4; ++a)
              if (a != f)
                k[j++] = el.nodes[e][a];
            std::sort(k.begin(), k.end());
            faces[4 * e + f] = {k, 4 * e + f};
          }
      std::sort(faces.begin(), faces.end());
      std::vector<int> neighbour(4 * el.n, -1);
      for (std::size_t k = 0; k + 1 < faces.size(); ++k)
        if (faces[k].first == faces[k + 1].first)
          {
            neighbour[faces[k].second]     = faces[k + 1].second / 4;
            neighbour[faces[k + 1].second] = faces[k].second / 4;
          }
      return neighbour;
    }
  } // namespace State
} // namespace shatter
