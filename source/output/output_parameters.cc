#include <shatter/output/output_parameters.h>

using namespace dealii;

namespace shatter
{
  namespace Output
  {
    void
    OutputParameters::declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Output");
      prm.declare_entry("Frame interval",
                        "0",
                        Patterns::Double(0),
                        "Simulated time between frames [s]: render states "
                        "and fragments.csv rows at every frame, .vtu/.vtp "
                        "files every 'Field output interval'; 0: only the "
                        "first and the last frame.");
      prm.declare_entry("Write frames",
                        "true",
                        Patterns::Bool(),
                        "Write ParaView frames (frames.pvd + .vtu files, "
                        "particles.pvd + .vtp files).");
      prm.declare_entry("Field output interval",
                        "0",
                        Patterns::Double(0),
                        "Simulated time between the frames that also get "
                        "ParaView files (.vtu of every body, .vtp of the "
                        "particles) [s], like LS-DYNA's d3plot interval "
                        "next to a finer animation; the first and the last "
                        "frame always get them. 0: every frame.");
      prm.declare_entry("Write render states",
                        "false",
                        Patterns::Bool(),
                        "Write the renderer's state files at every frame "
                        "(render/mesh.bin once, render/state_NNNN.bin: node "
                        "positions, failed elements, particles, nodal "
                        "damage), for shatter-render.");
      prm.declare_entry("History interval",
                        "10",
                        Patterns::Integer(1),
                        "Steps between rows of history.csv and probes.csv.");
      prm.declare_entry("Probe points",
                        "",
                        Patterns::Anything(),
                        "Points \"x,y,z; x,y,z\" in placed coordinates at "
                        "t = 0 [m]; the element holding each point is "
                        "followed and its fields written to probes.csv.");
      prm.declare_entry("Progress interval",
                        "2",
                        Patterns::Double(0),
                        "Wall seconds between progress lines on the "
                        "terminal.");
      prm.declare_entry("Checkpoint interval",
                        "0",
                        Patterns::Integer(0),
                        "Write OUTPUT_DIR/checkpoint.bin every this many "
                        "steps (the complete state; 'shatter SCENE.prm "
                        "--restart OUTPUT_DIR' continues from it). 0: by "
                        "wall time only.");
      prm.declare_entry("Checkpoint wall interval",
                        "600",
                        Patterns::Double(0),
                        "Write the checkpoint every this many wall seconds "
                        "[s]; 0: never by time. SIGINT and SIGTERM always "
                        "write one before the run stops.");
      prm.enter_subsection("Debris cloud");
      prm.declare_entry(
        "Bumper",
        "",
        Patterns::Anything(),
        "A body of Scene/Bodies: the bumper of a Whipple-shield "
        "shot. Then every frame adds a row to cloud.csv and "
        "summary.json has a section debris_cloud: the hole's "
        "diameter, the cloud's leading edge behind the bumper's "
        "rear face (99 % mass quantile) and its axial and radial velocities (99 % "
        "mass quantiles), its mass, kinetic energy, particles "
        "and molten fraction, and the scene's mass fraction faster "
        "than 1.1 times the impact speed (the cloud: what is behind the "
        "rear face moving downrange faster than a tenth of the "
        "impact speed). Empty: none of this.");
      prm.declare_entry("Axis point",
                        "0, 0, 0",
                        Parameters::vector_pattern(),
                        "A point of the impact axis [m] (the impact point).");
      prm.declare_entry("Axis direction",
                        "0, 0, -1",
                        Parameters::vector_pattern(),
                        "The impact direction (downrange; need not be unit).");
      prm.leave_subsection();
      prm.leave_subsection();
    }

    void
    OutputParameters::parse_parameters(ParameterHandler            &prm,
                                       const Parameters::InputFile &input)
    {
      prm.enter_subsection("Output");
      frame_interval        = prm.get_double("Frame interval");
      write_frames          = prm.get_bool("Write frames");
      field_output_interval = prm.get_double("Field output interval");
      write_render_states   = prm.get_bool("Write render states");
      history_interval      = prm.get_integer("History interval");
      probe_points      = Parameters::parse_point_list(prm.get("Probe points"),
                                                  "Output/Probe points");
      progress_interval = prm.get_double("Progress interval");
      checkpoint_interval      = prm.get_integer("Checkpoint interval");
      checkpoint_wall_interval = prm.get_double("Checkpoint wall interval");
      prm.enter_subsection("Debris cloud");
      cloud_bumper = Utilities::trim(prm.get("Bumper"));
      cloud_axis_point =
        Parameters::parse_point(prm.get("Axis point"),
                                "Output/Debris cloud/Axis point");
      const Point<3> d =
        Parameters::parse_point(prm.get("Axis direction"),
                                "Output/Debris cloud/Axis direction");
      for (unsigned int k = 0; k < 3; ++k)
        cloud_direction[k] = d[k];
      if (!(cloud_direction.norm() > 0))
        Parameters::throw_entry_error(
          input,
          "Output/Debris cloud",
          "Axis direction",
          "the zero vector has no direction; accepted: "
          "the impact direction, e.g. 0, 0, -1");
      prm.leave_subsection();
      prm.leave_subsection();
    }
  } // namespace Output
} // namespace shatter
