/**
 * @file
 * The linear tetrahedron's local face table, shared by the state, the
 * contact segments and the renderer (which needs nothing else of the
 * state).
 */
#ifndef shatter_state_tetrahedron_h
#define shatter_state_tetrahedron_h

namespace shatter
{
  namespace State
  {
    /**
     * Local vertices of the face opposite vertex f of a tetrahedron, in
     * the order whose normal (v1 - v0) x (v2 - v0) points out of a
     * positively oriented tetrahedron (contact segments, the renderer's
     * boundary faces and pieces).
     */
    inline constexpr unsigned int face_vertices[4][3] = {{1, 2, 3},
                                                         {0, 3, 2},
                                                         {0, 1, 3},
                                                         {0, 2, 1}};
  } // namespace State
} // namespace shatter

#endif
