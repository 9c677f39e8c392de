#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_simplex_p.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_fe.h>
#include <deal.II/grid/grid_tools.h>

#include <shatter/base/exceptions.h>
#include <shatter/state/setup.h>

#include <cmath>
#include <set>

namespace shatter
{
  namespace State
  {
    namespace
    {
      /** Reference data of one body from FEValues. */
      void
      add_body(const Scene::BodyParameters &p,
               const Material::MaterialParameters &material,
               const std::string &          input_name,
               Body &                       body,
               State &                      state)
      {
        const std::string where = input_name + ": Body " + p.name + "/Mesh";
        body.tria = std::make_unique<Triangulation<3>>();
        Mesh::create_mesh(p.mesh, *body.tria, where);
        Triangulation<3> &tria = *body.tria;

        // Placement: rotate about the mesh origin, then translate.
        if (p.rotation_angle != 0)
          GridTools::rotate(p.rotation_axis / p.rotation_axis.norm(),
                            p.rotation_angle,
                            tria);
        if (p.translation.norm() != 0)
          GridTools::shift(p.translation, tria);

        Nodes &   nodes    = state.nodes;
        Elements &elements = state.elements;

        // Nodes: the used vertices, in vertex order.
        body.node_begin = nodes.n;
        body.vertex_to_node.assign(tria.n_vertices(),
                                   numbers::invalid_unsigned_int);
        const auto &used = tria.get_used_vertices();
        const auto &vert = tria.get_vertices();
        for (unsigned int i = 0; i < tria.n_vertices(); ++i)
          if (used[i])
            {
              body.vertex_to_node[i] = nodes.n++;
              for (unsigned int d = 0; d < 3; ++d)
                nodes.x0.push_back(vert[i][d]);
            }
        body.node_end = nodes.n;
        nodes.mass.resize(nodes.n, 0.);

        // Elements: reference gradients, volume, lumped mass, by FEValues.
        const FE_SimplexP<3>   fe(1);
        const MappingFE<3>     mapping(fe);
        const QGaussSimplex<3> quadrature(1);
        FEValues<3>            fe_values(mapping,
                              fe,
                              quadrature,
                              update_gradients | update_values |
                                update_JxW_values);
        body.element_begin = elements.n;
        const double rho   = material.density;
        for (const auto &cell : tria.active_cell_iterators())
          {
            fe_values.reinit(cell);
            std::array<unsigned int, 4> n;
            for (unsigned int a = 0; a < 4; ++a)
              n[a] = body.vertex_to_node[cell->vertex_index(a)];

            // Signed volume from the vertices: catches inverted and
            // degenerate cells of a mesh file before FEValues hides them.
            const Tensor<1, 3> e1 = cell->vertex(1) - cell->vertex(0);
            const Tensor<1, 3> e2 = cell->vertex(2) - cell->vertex(0);
            const Tensor<1, 3> e3 = cell->vertex(3) - cell->vertex(0);
            const double       signed_volume = e1 * cross_product_3d(e2, e3) / 6;
            const double       scale =
              std::max({e1.norm(), e2.norm(), e3.norm()});
            const unsigned int c = cell->active_cell_index();
            AssertThrow(signed_volume > 1e-12 * scale * scale * scale,
                        ExcInput(where + ": cell " + std::to_string(c) +
                                 " at " +
                                 Utilities::to_string(cell->center()[0]) +
                                 ", " +
                                 Utilities::to_string(cell->center()[1]) +
                                 ", " +
                                 Utilities::to_string(cell->center()[2]) +
                                 (signed_volume < 0 ?
                                    " is inverted (negative volume " :
                                    " is degenerate (volume ") +
                                 Utilities::to_string(signed_volume) +
                                 " m^3); fix the mesh"));

            double volume = 0;
            for (unsigned int q = 0; q < quadrature.size(); ++q)
              volume += fe_values.JxW(q);
            for (unsigned int a = 0; a < 4; ++a)
              {
                double m = 0;
                for (unsigned int q = 0; q < quadrature.size(); ++q)
                  m += rho * fe_values.shape_value(a, q) * fe_values.JxW(q);
                nodes.mass[n[a]] += m;
                const Tensor<1, 3> g = fe_values.shape_grad(a, 0);
                for (unsigned int d = 0; d < 3; ++d)
                  elements.grad0.push_back(g[d]);
              }
            elements.nodes.push_back(n);
            elements.volume0.push_back(volume);
            ++elements.n;
          }
        body.element_end = elements.n;
      }

      /** Nodes selected by a boundary condition. */
      std::vector<unsigned int>
      select_nodes(const Scene::BoundaryConditionParameters &bc,
                   const Body &                               body,
                   const Nodes &                              nodes)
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
              bool take = bc.selector == Selector::all;
              if (bc.selector == Selector::box)
                {
                  take = true;
                  for (unsigned int d = 0; d < 3; ++d)
                    take = take && x[d] >= bc.box_lower[d] &&
                           x[d] <= bc.box_upper[d];
                }
              else if (bc.selector == Selector::plane)
                take = std::abs((x - bc.plane_point) * bc.normal) <=
                       bc.tolerance;
              if (take)
                selected.insert(i);
            }
        return {selected.begin(), selected.end()};
      }
    } // namespace

    void
    build(const Scene::SceneParameters &scene,
          const std::string &           input_name,
          State &                       state,
          Setup &                       setup)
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
                   state);
          state.nodes.body.resize(state.nodes.n);
          for (unsigned int i = body.node_begin; i < body.node_end; ++i)
            state.nodes.body[i] = b;
          state.elements.body.resize(state.elements.n, b);
        }

      Nodes &   nodes    = state.nodes;
      Elements &elements = state.elements;
      nodes.x = nodes.x0;
      nodes.v.assign(3 * nodes.n, 0.);
      nodes.constraint.assign(nodes.n, -1);
      elements.stress.assign(6 * elements.n, 0.);
      elements.jacobian.assign(elements.n, 1.);
      elements.force.assign(12 * elements.n, 0.);

      for (unsigned int i = 0; i < nodes.n; ++i)
        AssertThrow(nodes.mass[i] > 0,
                    ExcInput(input_name + ": body " +
                             setup.bodies[nodes.body[i]].name +
                             ": node " + std::to_string(i) +
                             " belongs to no element"));

      // Node -> element slots (CSR).
      nodes.slot_offset.assign(nodes.n + 1, 0);
      for (const auto &n : elements.nodes)
        for (const auto i : n)
          ++nodes.slot_offset[i + 1];
      for (unsigned int i = 0; i < nodes.n; ++i)
        nodes.slot_offset[i + 1] += nodes.slot_offset[i];
      nodes.slots.resize(4 * elements.n);
      {
        std::vector<unsigned int> fill(nodes.slot_offset.begin(),
                                       nodes.slot_offset.end() - 1);
        for (unsigned int e = 0; e < elements.n; ++e)
          for (unsigned int a = 0; a < 4; ++a)
            nodes.slots[fill[elements.nodes[e][a]]++] = 4 * e + a;
      }

      // Initial velocity: v0 + omega x (x - x_c) per body.
      for (unsigned int b = 0; b < setup.bodies.size(); ++b)
        {
          const Body &      body = setup.bodies[b];
          const auto &      p    = scene.bodies[b];
          Tensor<1, 3>      xc;
          double            m = 0;
          for (unsigned int i = body.node_begin; i < body.node_end; ++i)
            {
              for (unsigned int d = 0; d < 3; ++d)
                xc[d] += nodes.mass[i] * nodes.x0[3 * i + d];
              m += nodes.mass[i];
            }
          xc /= m;
          for (unsigned int i = body.node_begin; i < body.node_end; ++i)
            {
              const Tensor<1, 3> r({nodes.x0[3 * i] - xc[0],
                                    nodes.x0[3 * i + 1] - xc[1],
                                    nodes.x0[3 * i + 2] - xc[2]});
              const Tensor<1, 3> v =
                p.velocity + cross_product_3d(p.angular_velocity, r);
              for (unsigned int d = 0; d < 3; ++d)
                nodes.v[3 * i + d] = v[d];
            }
        }

      // Constraints.
      using Type = Scene::BoundaryConditionParameters::Type;
      for (const auto &bc : scene.boundary_conditions)
        {
          unsigned int b = 0;
          while (setup.bodies[b].name != bc.body)
            ++b;
          const auto selected = select_nodes(bc, setup.bodies[b], nodes);
          AssertThrow(!selected.empty(),
                      ExcInput(input_name + ": Boundary condition " +
                               bc.name + " selects no node of body " +
                               bc.body + "; check its Selector entries"));
          Constraint c;
          c.type     = bc.type == Type::fixed    ? Constraint::Type::fixed :
                       bc.type == Type::velocity ? Constraint::Type::velocity :
                                                   Constraint::Type::roller;
          c.normal   = {{bc.normal[0], bc.normal[1], bc.normal[2]}};
          c.function = numbers::invalid_unsigned_int;
          if (bc.type == Type::velocity)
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
                  throw ExcInput(input_name + ": Boundary condition " +
                                 bc.name + "/Velocity: " + message_of(e));
                }
              c.function = setup.velocity_functions.size();
              setup.velocity_functions.push_back(std::move(f));
            }
          const int index = state.constraints.size();
          state.constraints.push_back(c);
          for (const auto i : selected)
            nodes.constraint[i] = index;
        }

      setup.quality = mesh_quality(state);
    }

    MeshQuality
    mesh_quality(const State &state)
    {
      const Nodes &   nodes    = state.nodes;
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
                  l2 += std::pow(nodes.x0[3 * n[a] + d] -
                                   nodes.x0[3 * n[b] + d],
                                 2);
                q.min_edge = std::min(q.min_edge, std::sqrt(l2));
                q.max_edge = std::max(q.max_edge, std::sqrt(l2));
                // The gradient of N_a is normal to the face opposite a:
                // the dihedral angle at the edge shared by the faces
                // opposite a and b is pi - angle(grad N_a, grad N_b).
                const double *ga = &elements.grad0[12 * e + 3 * a];
                const double *gb = &elements.grad0[12 * e + 3 * b];
                const double  dot = ga[0] * gb[0] + ga[1] * gb[1] + ga[2] * gb[2];
                const double  na  = std::sqrt(ga[0] * ga[0] + ga[1] * ga[1] + ga[2] * ga[2]);
                const double  nb  = std::sqrt(gb[0] * gb[0] + gb[1] * gb[1] + gb[2] * gb[2]);
                const double  angle =
                  180 - std::acos(std::clamp(dot / (na * nb), -1., 1.)) * 180 / M_PI;
                if (angle < q.min_dihedral_angle)
                  {
                    q.min_dihedral_angle   = angle;
                    q.min_dihedral_element = e;
                  }
              }
        }
      return q;
    }
  } // namespace State
} // namespace shatter
