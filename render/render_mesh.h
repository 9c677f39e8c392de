/**
 * @file
 * The reference mesh the renderer works on (render/mesh.bin of a run): the
 * tetrahedra, their bodies and their face neighbours.
 */
#ifndef shatter_render_render_mesh_h
#define shatter_render_render_mesh_h

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace shatter
{
  namespace Render
  {
    /** The reference mesh and its boundary faces (from render/mesh.bin). */
    struct RenderMesh
    {
      std::vector<double>                      x0;
      std::vector<std::array<unsigned int, 4>> tets;
      std::vector<unsigned int>                element_body, node_body;
      /** The nodes' lumped masses [kg] (empty in mesh.bin files written
       *  without them: the radiograph then takes the volumes). */
      std::vector<double> node_mass;
      /** CRC-32 of the writing run's physics entries (0: not recorded). */
      std::uint32_t scene_hash = 0;
      /** Per element face 4 e + f: the element across it, or -1. */
      std::vector<int> neighbour;

      static RenderMesh
      read(const std::string &file);
    };
  } // namespace Render
} // namespace shatter

#endif
