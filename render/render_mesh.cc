#include "render_mesh.h"

#include <shatter/output/state_file.h>
#include <shatter/state/tetrahedron.h>

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace shatter
{
  namespace Render
  {
    using State::face_vertices; // (shatter/state/tetrahedron.h)

    RenderMesh
    RenderMesh::read(const std::string &file)
    {
      const auto s = Output::StateFile::read(file);
      RenderMesh m;
      m.x0              = s.f64("x0");
      const auto    &t  = s.u32("tets");
      const auto    &eb = s.u32("element_body");
      const auto    &nb = s.u32("node_body");
      const unsigned n  = t.size() / 4;
      if (t.size() != 4 * std::size_t(n) || eb.size() != n ||
          nb.size() * 3 != m.x0.size())
        throw std::runtime_error("'" + file + "': inconsistent array sizes");
      m.tets.resize(n);
      for (unsigned e = 0; e < n; ++e)
        for (unsigned a = 0; a < 4; ++a)
          {
            m.tets[e][a] = t[4 * e + a];
            if (t[4 * e + a] >= nb.size())
              throw std::runtime_error("'" + file + "': element " +
                                       std::to_string(e) + " refers to node " +
                                       std::to_string(t[4 * e + a]) + " of " +
                                       std::to_string(nb.size()));
          }
      m.element_body.assign(eb.begin(), eb.end());
      m.node_body.assign(nb.begin(), nb.end());
      if (s.has("node_mass"))
        {
          m.node_mass = s.f64("node_mass");
          if (m.node_mass.size() != nb.size())
            throw std::runtime_error(
              "'" + file + "': " + std::to_string(m.node_mass.size()) +
              " node masses for " + std::to_string(nb.size()) + " nodes");
        }
      if (s.has("scene_hash") && !s.u32("scene_hash").empty())
        m.scene_hash = s.u32("scene_hash")[0];
      // Face neighbours by sorting the faces' sorted vertex triples.
      std::vector<std::pair<std::array<unsigned int, 3>, unsigned int>> faces;
      faces.reserve(4 * std::size_t(n));
      for (unsigned e = 0; e < n; ++e)
        for (unsigned f = 0; f < 4; ++f)
          {
            std::array<unsigned int, 3> k = {{m.tets[e][face_vertices[f][0]],
                                              m.tets[e][face_vertices[f][1]],
                                              m.tets[e][face_vertices[f][2]]}};
            std::sort(k.begin(), k.end());
            faces.emplace_back(k, 4 * e + f);
          }
      std::sort(faces.begin(), faces.end());
      m.neighbour.assign(4 * std::size_t(n), -1);
      for (std::size_t q = 0; q + 1 < faces.size(); ++q)
        if (faces[q].first == faces[q + 1].first)
          {
            m.neighbour[faces[q].second]     = faces[q + 1].second / 4;
            m.neighbour[faces[q + 1].second] = faces[q].second / 4;
          }
      return m;
    }
  } // namespace Render
} // namespace shatter
