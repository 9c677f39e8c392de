/**
 * @file
 * What the messages of a run say about its state: where an element is,
 * the hot spots of a blown-up state, and the check of the bodies against
 * the rigid planes at the start.
 */
#ifndef shatter_state_diagnostics_h
#define shatter_state_diagnostics_h

#include <shatter/scene/scene_parameters.h>
#include <shatter/state/setup.h>
#include <shatter/state/state.h>

#include <cstdint>
#include <string>
#include <vector>

namespace shatter
{
  namespace State
  {
    /** "element e (body B, cell c, at x, y, z m)", or what limited a step
     *  when @p e is no element. */
    std::string
    describe_element(const State       &state,
                     const Setup       &setup,
                     const unsigned int e);

    /** The fastest node (whether it is a particle, by @p is_particle,
     *  which may be null) and the unfailed element of the largest specific
     *  internal energy, for a blow-up's message. */
    std::string
    hot_spots(const State                     &state,
              const Setup                     &setup,
              const std::vector<std::uint8_t> *is_particle);

    /**
     * A body wholly behind a rigid plane is outside the domain of the
     * scene: an input error naming @p file_name, the body, the plane and
     * its deepest node.  A body partly behind one starts penetrated; that
     * penetration is ignored (per-node offsets, LS-DYNA IGNORE) and added
     * to the set-up's warnings.
     */
    void
    check_bodies_against_planes(const Scene::SceneParameters &scene,
                                const std::string            &file_name,
                                const State                  &state,
                                Setup                        &setup);
  } // namespace State
} // namespace shatter

#endif
