// Bad input stops the run before it starts, with a message that names the
// file, the line and what is accepted, and a non-zero exit status: unknown
// entry, wrong type, out-of-range value, missing mesh file, unknown names,
// a missing required entry, a missing parameter file, a bad command line;
// an empty output folder, an infinite end time, a zero penalty scale, an
// include cycle and a fifo as the mesh file (issue 19: each wrote into /,
// never ended, switched contact off, crashed or hung); an entry set twice in
// a subsection (deal.II keeps the last silently); a byte-order mark is read.
#include <shatter/time/simulator.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

namespace
{
  const std::string good = R"(subsection Simulation
  set End time = 1e-5
  set Output directory = out_bad
end
subsection Scene
  set Bodies = bar
  set Materials = steel
end
subsection Material steel
  set Model = hypoelastic
  set Density = 7850
  set Young's modulus = 210e9
  set Poisson's ratio = 0.3
end
subsection Body bar
  set Material = steel
  subsection Mesh
    set Shape = box
    set Upper corner = 0.01, 0.01, 0.01
    set Element size = 0.005
  end
end
)";

  /** @p good with line @p line (1-based) replaced by @p text. */
  std::string
  with_line(const unsigned int line, const std::string &text)
  {
    std::istringstream in(good);
    std::ostringstream out;
    std::string        l;
    for (unsigned int k = 1; std::getline(in, l); ++k)
      out << (k == line ? text : l) << '\n';
    return out.str();
  }

  /** Write @p text to @p file, read and set up; return the message. */
  std::string
  error_of(const std::string &file, const std::string &text)
  {
    std::ofstream(file) << text;
    try
      {
        const Parameters::InputFile input(file);
        const AllParameters         params = AllParameters::read(input);
        Time::RunOptions            options;
        options.overwrite = true;
        options.verbose   = false;
        Time::Simulator sim(params, options);
        sim.setup();
      }
    catch (const ExcInput &e)
      {
        return message_of(e);
      }
    return "";
  }

  void
  expect(const std::string              &what,
         const std::string              &file,
         const std::string              &text,
         const std::vector<std::string> &pieces)
  {
    const std::string m  = error_of(file, text);
    bool              ok = !m.empty();
    for (const auto &p : pieces)
      ok = ok && m.find(p) != std::string::npos;
    deallog << what << ": error names";
    for (const auto &p : pieces)
      deallog << " [" << p << "]";
    deallog << ": " << (ok ? "yes" : "NO") << std::endl;
    AssertThrow(ok, ExcMessage(what + ": got message '" + m + "'"));
  }

  void
  expect_exit(const std::string &what,
              const std::string &arguments,
              const int          code,
              const std::string &piece)
  {
    const std::string cmd =
      std::string(SHATTER_EXECUTABLE) + " " + arguments + " > exit.log 2>&1";
    const int         status = std::system(cmd.c_str());
    const int         rc     = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream     in("exit.log");
    std::stringstream log;
    log << in.rdbuf();
    const bool ok = rc == code && log.str().find(piece) != std::string::npos;
    deallog << what << ": exit status " << rc << ", message names [" << piece
            << "]: " << (ok ? "yes" : "NO") << std::endl;
    AssertThrow(ok, ExcMessage(what + ": " + log.str()));
  }
} // namespace

int
main()
{
  initlog();
  AssertThrow(error_of("good.prm", good).empty(), ExcInternalError());

  expect("unknown entry",
         "unknown.prm",
         with_line(2, "  set End tme = 1e-5"),
         {"unknown.prm", "2", "End tme"});
  expect("wrong type",
         "type.prm",
         with_line(20, "    set Element size = five"),
         {"type.prm", "20", "Element size", "five"});
  expect("Poisson's ratio 0.5",
         "nu.prm",
         with_line(13, "  set Poisson's ratio = 0.5"),
         {"nu.prm:13", "Poisson's ratio", "-1 < nu < 0.5"});
  expect("negative density",
         "rho.prm",
         with_line(11, "  set Density = -7850"),
         {"rho.prm:11", "Density", "> 0"});
  expect("zero time step factor",
         "factor.prm",
         with_line(2,
                   "  set End time = 1e-5\n  set Time step safety factor = 0"),
         {"factor.prm:3", "Time step safety factor", "> 0"});
  expect(
    "tensile strength without a fracture energy",
    "brittle.prm",
    with_line(13,
              "  set Poisson's ratio = 0.3\n  set Damage = brittle\n"
              "  subsection Brittle\n    set Tensile strength = 40e6\n  end"),
    {"brittle.prm", "Brittle", "Fracture energy", "K_IC"});
  expect(
    "spall pressure with a tensile strength",
    "spall.prm",
    with_line(
      13,
      "  set Poisson's ratio = 0.3\n  set Damage = brittle\n"
      "  subsection Brittle\n    set Tensile strength = 40e6\n"
      "    set Fracture energy = 50\n    set Spall pressure = 40e6\n  end"),
    {"spall.prm", "Spall pressure", "accepted: 0"});
  expect("empty output directory (wrote into /)",
         "outdir.prm",
         with_line(3, "  set Output directory ="),
         {"outdir.prm:3", "Output directory", "accepted: a folder of its own"});
  expect("infinite end time (never ended)",
         "inf.prm",
         with_line(2, "  set End time = inf"),
         {"inf.prm:2", "End time", "finite"});
  expect("zero penalty scale (switched all contact off)",
         "penalty.prm",
         good + "subsection Contact\n  set Penalty scale = 0\nend\n",
         {"penalty.prm", "Penalty scale", "rigid planes", "> 0"});
  expect("a penalty scale that is not a number",
         "penalty_word.prm",
         good + "subsection Contact\n  set Penalty scale = stiff\nend\n",
         {"penalty_word.prm", "Penalty scale", "'stiff'", "auto"});
  std::string fluid = with_line(12, "  set Strength = none");
  fluid.erase(fluid.find("  set Poisson's ratio = 0.3\n"), 28);
  expect("a strength-free material without an equation of state",
         "no_eos.prm",
         fluid,
         {"no_eos.prm", "Equation of state", "mie-gruneisen"});
  expect(
    "a strength-free material with elastic constants",
    "fluid_E.prm",
    with_line(13, "  set Strength = none"),
    {"fluid_E.prm", "Young's modulus", "Strength = none", "remove the entry"});
  expect("an entry set twice in one subsection (the last won silently)",
         "twice.prm",
         with_line(11, "  set Density = 7850\n  set Density = 785"),
         {"twice.prm:12",
          "Density",
          "line 11",
          "Material steel",
          "once per subsection"});
  expect("a subsection written twice with the same entry",
         "twice_block.prm",
         good + "subsection Material steel\n  set Density = 7800\nend\n",
         {"twice_block.prm:24", "Density", "line 11", "once per subsection"});
  {
    // Continued lines and a subsection opened twice with different entries
    // are fine.
    const std::string m = error_of(
      "continued.prm",
      with_line(11, "  set Density = \\\n     7850") +
        "subsection Simulation\n  set Time step safety factor = 0.8\nend\n");
    deallog
      << "continued lines and a subsection opened twice with other entries are read: "
      << (m.empty() ? "yes" : "NO") << std::endl;
    AssertThrow(m.empty(), ExcMessage(m));
  }
  std::ofstream("self.prm") << "include self.prm\n";
  expect("a file that includes itself (crashed the parser)",
         "includer.prm",
         "include self.prm\n" + good,
         {"self.prm:1", "include self.prm", "cycle"});
  {
    ::unlink("fifo.msh");
    AssertThrow(::mkfifo("fifo.msh", 0600) == 0, ExcMessage("mkfifo"));
    expect("a fifo as the mesh file (hung)",
           "fifo.prm",
           with_line(18, "    set Shape = gmsh\n    set File name = fifo.msh"),
           {"fifo.prm", "File name", "not a regular file"});
    ::unlink("fifo.msh");
  }
  deallog << "a UTF-8 byte-order mark is read: "
          << (error_of("bom.prm", "\xEF\xBB\xBF" + good).empty() ? "yes" : "NO")
          << std::endl;
  AssertThrow(error_of("bom.prm", "\xEF\xBB\xBF" + good).empty(),
              ExcMessage("a byte-order mark is a parse error"));
  {
    auto bc = [](const std::string &velocity) {
      return with_line(
               7, "  set Materials = steel\n  set Boundary conditions = pull") +
             "subsection Boundary condition pull\n  set Body = bar\n"
             "  set Type = velocity\n  set Selector = boundary id\n"
             "  set Boundary ids = 5\n  set Velocity = " +
             velocity + "\nend\n";
    };
    expect("a velocity expression with a syntax error (was an internal error)",
           "bc_syntax.prm",
           bc("0; 0; 2*"),
           {"bc_syntax.prm",
            "Boundary condition pull/Velocity",
            "2*",
            "vx; vy; vz"});
    expect("a velocity of 1/0 (was a blown-up time step)",
           "bc_inf.prm",
           bc("0; 0; 1/0"),
           {"bc_inf.prm", "Boundary condition pull/Velocity", "inf", "finite"});
  }
  expect("unknown model",
         "model.prm",
         with_line(10, "  set Model = elastic"),
         {"model.prm:10", "Model", "hypoelastic"});
  expect("unknown material of a body",
         "material.prm",
         with_line(16, "  set Material = copper"),
         {"material.prm:16", "copper", "steel"});
  expect("missing mesh file",
         "mesh.prm",
         with_line(18, "    set Shape = gmsh\n    set File name = no_such.msh"),
         {"mesh.prm:19", "File name", "no_such.msh"});
  expect("missing required shape",
         "shape.prm",
         with_line(18, ""),
         {"shape.prm", "Shape", "required", "box"});
  {
    std::string m;
    try
      {
        Parameters::InputFile input("does_not_exist.prm");
      }
    catch (const ExcInput &e)
      {
        m = message_of(e);
      }
    const bool ok = m.find("does_not_exist.prm") != std::string::npos;
    deallog << "missing parameter file: error names the file: "
            << (ok ? "yes" : "NO") << std::endl;
    AssertThrow(ok, ExcInternalError());
  }

  // The executable: exit status 1 for bad input, 2 for a bad command line.
  std::ofstream("typo.prm") << with_line(2, "  set End tme = 1e-5");
  expect_exit("shatter typo.prm", "typo.prm", 1, "End tme");
  expect_exit("shatter good.prm with checkpoints",
              "good.prm --overwrite --set \"Output/Checkpoint interval=5\"",
              0,
              "done:");
  expect_exit(
    "shatter --restart with an end time before the checkpoint (ran nothing)",
    "good.prm --restart out_bad --set \"Simulation/End time=1e-9\"",
    1,
    "not before 'Simulation/End time'");
  expect_exit("shatter --threads x", "--threads x good.prm", 2, "--threads");
  expect_exit("shatter --threads 99999999999999999999 (was silently 2)",
              "--threads 99999999999999999999 good.prm",
              2,
              "from 1 to 4096");
  expect_exit("shatter --set \"=5\"",
              "--set \"=5\" good.prm",
              1,
              "no entry before '='");
  expect_exit("shatter --set with an unknown entry",
              "--set \"Simulation/Nope=1\" good.prm",
              1,
              "Nope");
  deallog << "OK" << std::endl;
}
