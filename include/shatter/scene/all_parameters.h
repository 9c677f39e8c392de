/**
 * @file
 * All parameters of a run, read from a parameter file in two passes.
 */
#ifndef shatter_scene_all_parameters_h
#define shatter_scene_all_parameters_h

#include <shatter/base/parameters.h>
#include <shatter/output/output_parameters.h>
#include <shatter/output/render_parameters.h>
#include <shatter/particles/particle_parameters.h>
#include <shatter/scene/scene_parameters.h>
#include <shatter/time/simulation_parameters.h>

#include <cstdint>
#include <string>
#include <vector>

namespace shatter
{
  struct AllParameters
  {
    Time::SimulationParameters    simulation;
    Output::OutputParameters      output;
    Contact::ContactParameters    contact;
    Particles::ParticleParameters particles;
    Render::RenderParameters      render;
    Scene::SceneParameters        scene;
    /** The file they came from (for messages). */
    std::string file_name;
    /**
     * Every entry that decides the physics, "Subsection/Entry = value",
     * sorted: all but subsections Output and Render and the entries
     * Simulation/End time and Simulation/Output directory.  A checkpoint
     * stores them; a restart with any of them changed is refused with the
     * list of changes.
     */
    std::vector<std::string> physics_entries;

    /** physics_entries as one text, an entry a line (in checkpoints). */
    std::string
    physics_text() const;

    /** zlib's CRC-32 of physics_text() (render states' "scene_hash"). */
    std::uint32_t
    physics_hash() const;

    /** Declare every entry for a scene with the given named lists. */
    static void
    declare_parameters(dealii::ParameterHandler &prm,
                       const Scene::SceneNames  &names);

    /**
     * Read @p input: first the named lists, then everything, strictly
     * (unknown entries and bad values are errors naming file and line).
     */
    static AllParameters
    read(const Parameters::InputFile &input);

    /**
     * Print every entry with documentation; @p input (may be null) supplies
     * the named lists, otherwise one example of each is shown.
     */
    static void
    print(std::ostream &out, const Parameters::InputFile *input);
  };
} // namespace shatter

#endif
