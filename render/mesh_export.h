/**
 * @file
 * Fragment and debris surfaces for DCC tools (Blender, Houdini): one file
 * per frame with every reconstructed piece (Render/Mesh export), binary
 * PLY or OBJ with its MTL.  Each piece is a closed, outward-oriented
 * triangle mesh with its own vertices, per-vertex normals (area-weighted
 * over its faces), its material colour and a piece id.
 *
 * VTK 9.1's vtkPLYWriter writes neither normals nor an integer face
 * property (its documentation: "cannot handle normals or vectors", RGB
 * only), and vtkOBJWriter no groups or materials, so both files are
 * written here, in the formats' own layout; the tests read them back with
 * VTK's vtkPLYReader and vtkOBJReader.
 */
#ifndef shatter_render_mesh_export_h
#define shatter_render_mesh_export_h

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace shatter
{
  namespace Render
  {
    /** One closed piece: a fragment or a particle's debris shape. */
    struct ExportPiece
    {
      /** Fragment f (0..n_fragments-1) of the frame, or n_fragments + node
       *  for a particle (the node number is the same in every frame). */
      std::uint32_t id = 0;
      /** true: a particle's piece. */
      bool particle = false;
      /** Body of the piece (its material colour). */
      std::uint32_t body = 0;
      /** RGB in [0, 1]. */
      std::array<float, 3> colour{{1, 1, 1}};
      /** Vertex positions, 3 per vertex [m]. */
      std::vector<float> x;
      /** Triangles, 3 vertex indices each, counter-clockwise seen from
       *  outside. */
      std::vector<std::uint32_t> triangles;
    };

    /** The pieces of one frame and where they came from. */
    struct ExportFrame
    {
      double                   time  = 0;
      unsigned int             index = 0;
      std::vector<ExportPiece> pieces;
    };

    /**
     * Binary little-endian PLY: element vertex (float x y z nx ny nz,
     * uchar red green blue), element face (list uchar int vertex_indices,
     * int piece, uchar particle).
     */
    void
    write_ply(const ExportFrame &frame, const std::string &file);

    /**
     * Wavefront OBJ with one object per piece ("o fragment_F" or
     * "o particle_NODE"), normals and a material per body colour in an
     * MTL file next to it (same name, .mtl).
     */
    void
    write_obj(const ExportFrame &frame, const std::string &file);

    /** Enclosed volume of all pieces (divergence theorem) [m^3]. */
    double
    enclosed_volume(const ExportFrame &frame);
  } // namespace Render
} // namespace shatter

#endif
