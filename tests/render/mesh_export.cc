// Fragment meshes for DCC tools (Render/Mesh export): a small fractured
// mesh (a unit box of 4 x 4 x 4 x 6 tetrahedra with a failed slab and
// scattered failed elements; nodes whose elements have all failed are
// particles, flown off) is written as render states and rendered by
// shatter-render's own loop with Mesh export = ply, then obj.  Each file
// is read back with VTK's readers (vtkPLYReader, vtkOBJReader: readers
// independent of the writer) and checked:
//  - closed: every edge of the triangles is shared by exactly two of them;
//  - the enclosed volume (divergence theorem on the read-back triangles)
//    is that of the reconstructed pieces (CGAL's PMP::volume of the
//    renderer's surfaces, no clean-up): within 1e-5 (float coordinates;
//    the issue asks 1 %); those pieces hold the mesh volume, 1 m^3,
//    within 3 % (exactly in the reference configuration; the virtual
//    tetrahedra of moved fragments stretch with their base triangles);
//  - the PLY's piece ids (read from its binary face records) and the OBJ's
//    objects are one per reconstructed owner (fragments + particles).

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>

#include <shatter/output/state_file.h>

#include <CGAL/Polygon_mesh_processing/measure.h>
#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkOBJReader.h>
#include <vtkPLYReader.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "../tests.h"

#include "cleanup.h"
#include "fractured_box.h"
#include "reconstruction.h"
#include "renderer.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

namespace
{
  /** Closedness and enclosed volume of the triangles of @p poly. */
  std::pair<bool, double>
  closed_and_volume(vtkPolyData *poly)
  {
    std::map<std::pair<vtkIdType, vtkIdType>, int> edges;
    double                                         V     = 0;
    vtkCellArray                                  *polys = poly->GetPolys();
    polys->InitTraversal();
    vtkIdType        n;
    const vtkIdType *ids;
    bool             triangles = true;
    while (polys->GetNextCell(n, ids))
      {
        triangles = triangles && n == 3;
        if (n != 3)
          continue;
        double p[3][3];
        for (unsigned int k = 0; k < 3; ++k)
          {
            poly->GetPoints()->GetPoint(ids[k], p[k]);
            const vtkIdType a = ids[k], b = ids[(k + 1) % 3];
            ++edges[{std::min(a, b), std::max(a, b)}];
          }
        V += (p[0][0] * (p[1][1] * p[2][2] - p[1][2] * p[2][1]) -
              p[0][1] * (p[1][0] * p[2][2] - p[1][2] * p[2][0]) +
              p[0][2] * (p[1][0] * p[2][1] - p[1][1] * p[2][0])) /
             6;
      }
    bool closed = triangles && !edges.empty();
    for (const auto &[e, count] : edges)
      closed = closed && count == 2;
    return {closed, V};
  }
} // namespace

int
main()
{
  initlog();
  namespace fs        = std::filesystem;
  const fs::path run  = "run";
  const auto     box  = fractured_box(run);
  const auto    &mesh = box.mesh;
  const auto    &x = box.x, &damage = box.damage;
  const auto    &failed = box.failed, &particle = box.particle;
  write_state(box, x, 1e-3, (run / "render" / "state_0000.bin").string());

  // The owners the renderer draws (fragments and particle pieces) and
  // their volume, as shatter-render builds them (split points from the
  // damage, rotating virtual tetrahedra, no clean-up).
  Render::ReconstructionHistory history;
  Render::ReconstructionOptions ro;
  ro.damage_threshold = 0.5;
  ro.rotate           = true;
  const auto r =
    Render::reconstruct(mesh, x, failed, particle, &history, &damage, ro);
  const auto        meshes        = Render::surface_meshes(r);
  const std::size_t owners        = meshes.size();
  double            pieces_volume = 0;
  for (const auto &sm : meshes)
    pieces_volume += CGAL::Polygon_mesh_processing::volume(*sm.mesh);
  check_relative("reconstructed pieces' volume [m^3] against the mesh's (the "
                 "virtual tetrahedra of moved pieces stretch)",
                 pieces_volume,
                 1.,
                 0.03);

  Render::RenderParameters params;
  params.width          = 64;
  params.height         = 36;
  params.supersampling  = 1;
  params.simplification = "none";
  for (const std::string format : {"ply", "obj"})
    {
      params.mesh_export = format;
      Render::render_run(run.string(), params);
      const std::string file =
        (run / "meshes" / ("frame_0000." + format)).string();
      vtkPolyData         *poly = nullptr;
      vtkNew<vtkPLYReader> ply;
      vtkNew<vtkOBJReader> obj;
      if (format == "ply")
        {
          ply->SetFileName(file.c_str());
          ply->Update();
          poly = ply->GetOutput();
        }
      else
        {
          obj->SetFileName(file.c_str());
          obj->Update();
          poly = obj->GetOutput();
        }
      const auto [closed, volume] = closed_and_volume(poly);
      deallog << format
              << ": read back by VTK, closed: " << (closed ? "yes" : "NO")
              << std::endl;
      AssertThrow(closed, ExcMessage(format + ": the surface is not closed"));
      check_relative(format + ": enclosed volume [m^3] against the pieces'",
                     volume,
                     pieces_volume,
                     1e-5);

      // Pieces: PLY face records (uchar 3, 3 x int, int piece, uchar
      // particle) after the vertices (6 floats, 3 uchar); OBJ objects.
      std::set<std::int32_t> pieces;
      std::ifstream          in(file, std::ios::binary);
      std::string            line;
      if (format == "ply")
        {
          std::size_t n_v = 0, n_f = 0;
          while (std::getline(in, line) && line != "end_header")
            {
              if (line.rfind("element vertex ", 0) == 0)
                n_v = std::stoul(line.substr(15));
              if (line.rfind("element face ", 0) == 0)
                n_f = std::stoul(line.substr(13));
            }
          in.seekg(27 * n_v, std::ios::cur);
          for (std::size_t f = 0; f < n_f; ++f)
            {
              char rec[18];
              in.read(rec, 18);
              std::int32_t id;
              std::memcpy(&id, rec + 13, 4);
              pieces.insert(id);
            }
          AssertThrow(in, ExcMessage("ply: short file"));
        }
      else
        {
          std::int32_t k = 0;
          while (std::getline(in, line))
            if (line.rfind("o ", 0) == 0)
              pieces.insert(k++);
        }
      deallog << format << ": one piece per fragment and particle: "
              << (pieces.size() == owners ? "yes" : "NO") << std::endl;
      AssertThrow(pieces.size() == owners,
                  ExcMessage(format + ": " + std::to_string(pieces.size()) +
                             " pieces, " + std::to_string(owners) + " owners"));
    }
  deallog << "OK" << std::endl;
}
