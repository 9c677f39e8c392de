/**
 * @file
 * The layout of the contact interfaces (contact_forces.csv): three force
 * components per interface, first every rigid plane against the mesh nodes
 * and the particles of every body, then (with mesh contact) the slaves of
 * every body, mesh nodes or particles, against the surface of every body.
 * Contact::ContactSolver::interface_names() names them in this order; the
 * contact solver and the kinematic walls of the node pass write into it.
 */
#ifndef shatter_state_contact_interfaces_h
#define shatter_state_contact_interfaces_h

namespace shatter
{
  namespace State
  {
    /** First of the three components of plane @p p against body @p b's
     *  mesh nodes (@p particle 0) or particles (1). */
    inline unsigned int
    plane_interface(const unsigned int p,
                    const unsigned int b,
                    const unsigned int particle,
                    const unsigned int n_bodies)
    {
      return 3 * (2 * (p * n_bodies + b) + particle);
    }

    /** First of the three components of body @p a's slaves (mesh nodes or
     *  particles) against body @p b's surface. */
    inline unsigned int
    mesh_interface(const unsigned int a,
                   const unsigned int b,
                   const unsigned int particle,
                   const unsigned int n_planes,
                   const unsigned int n_bodies)
    {
      return 3 * (2 * n_planes * n_bodies + 2 * (a * n_bodies + b) + particle);
    }

    /** Number of doubles of the layout. */
    inline unsigned int
    n_interface_values(const unsigned int n_planes,
                       const unsigned int n_bodies,
                       const bool         mesh_contact)
    {
      return 3 * (2 * n_planes * n_bodies +
                  (mesh_contact ? 2 * n_bodies * n_bodies : 0));
    }
  } // namespace State
} // namespace shatter

#endif
