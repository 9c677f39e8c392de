/**
 * @file
 * Reading parameter files: the two-pass scheme for named lists (bodies,
 * materials, boundary conditions are declared by name in the file itself),
 * command-line overrides, and error messages that name file and line.
 */
#ifndef shatter_base_parameters_h
#define shatter_base_parameters_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <string>
#include <vector>

namespace shatter
{

  namespace Parameters
  {
    /**
     * A parameter file together with the command-line overrides
     * (`--set "Sub/Entry=value"`) that apply to it.
     */
    class InputFile
    {
    public:
      /**
       * Read the file (throws ExcInput if it cannot be opened).  The text is
       * kept so that later errors can name the line of an entry.
       */
      InputFile(const std::string              &filename,
                const std::vector<std::string> &overrides = {});

      /**
       * Build from a string (used by tests); @p name is used in messages.
       */
      static InputFile
      from_string(const std::string &text, const std::string &name);

      /**
       * Parse into @p prm, then apply the overrides.  With
       * @p skip_undefined, entries not declared in @p prm are ignored (the
       * first pass that only reads the named lists).  Errors are rethrown as
       * ExcInput naming the file and line.
       */
      void
      parse(dealii::ParameterHandler &prm, const bool skip_undefined) const;

      /**
       * "file:line" of `set entry` in the subsection @p path (subsections
       * separated by '/'), or "file" if the entry is not written there.
       */
      std::string
      where(const std::string &path, const std::string &entry) const;

      /** Name of the file. */
      const std::string &
      name() const
      {
        return filename;
      }

      /** Directory of the file (to resolve relative paths in it). */
      std::string
      directory() const;

    private:
      /** Refuse include cycles (deal.II recurses into them until the stack
       *  overflows); @p chain holds the canonical names of the including
       *  files. */
      static void
      check_includes(const std::string              &file,
                     const std::string              &content,
                     const std::vector<std::string> &chain);

      /** Refuse an entry set twice in one subsection of one file (deal.II
       *  keeps the last silently), naming both lines; subsections opened
       *  twice are merged, their entries checked as one. */
      static void
      check_duplicates(const std::string &file, const std::string &content);
      /** A value longer than 64 KiB, or a token of it that is a
       *  non-finite number (inf, nan, 1e999), is an ExcInput naming
       *  @p where (file:line or the --set option) and @p entry. */
      static void
      check_value(const std::string &where,
                  const std::string &entry,
                  const std::string &value);

      InputFile() = default;

      std::string              filename;
      std::string              text;
      std::vector<std::string> overrides;
    };

    /**
     * Parse "a, b, c" into a point; throws ExcInput naming @p what.
     */
    dealii::Point<3>
    parse_point(const std::string &s, const std::string &what);

    /** Parse a list of points "x,y,z; x,y,z". */
    std::vector<dealii::Point<3>>
    parse_point_list(const std::string &s, const std::string &what);

    /** Parse a comma separated list of names. */
    std::vector<std::string>
    parse_names(const std::string &s);

    /** Pattern of a 3-vector "x, y, z". */
    dealii::Patterns::List
    vector_pattern();

    /**
     * Resolve @p path relative to @p directory unless it is absolute.
     */
    std::string
    resolve_path(const std::string &path, const std::string &directory);

    /**
     * Read the entry @p entry of the current subsection (named @p path) and
     * check it against @p options ("a|b|c").  An empty value is an error
     * naming the accepted values: such entries are required, with no
     * silent default.
     */
    std::string
    get_required_selection(dealii::ParameterHandler &prm,
                           const InputFile          &input,
                           const std::string        &path,
                           const std::string        &entry,
                           const std::string        &options);

    /**
     * Throw ExcInput with "where: entry 'name' = value: message".
     */
    [[noreturn]] void
    throw_entry_error(const InputFile   &input,
                      const std::string &path,
                      const std::string &entry,
                      const std::string &message);
  } // namespace Parameters
} // namespace shatter

#endif
