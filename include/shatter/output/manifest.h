/**
 * @file
 * The output folder contract (doc/user-guide.md, "The output folder"):
 * a run writes only inside its output folder, keeps a manifest of what it
 * wrote there (OUTPUT_DIR/.shatter-manifest, one path relative to the
 * folder per line), and --overwrite removes exactly what the previous
 * run's manifest lists; a lock (flock on OUTPUT_DIR/.shatter-lock) is held
 * for the whole run, so that two runs never write into one folder.
 */
#ifndef shatter_output_manifest_h
#define shatter_output_manifest_h

#include <string>
#include <vector>

namespace shatter
{
  namespace Output
  {
    namespace Manifest
    {
      /** The manifest's and the lock's file names in an output folder. */
      constexpr const char *file_name = ".shatter-manifest";
      constexpr const char *lock_name = ".shatter-lock";

      /**
       * Take the lock of @p dir (which must exist) for the rest of the
       * process, or until release(); returns whether it took it: a folder
       * this process or its parent process (the run whose 'Render after
       * run' started this one) holds is not locked again.  Throws
       * std::runtime_error naming the folder and the process that holds
       * it.
       */
      bool
      lock(const std::string &dir);

      /** Give up the lock of @p dir (if this process holds it). */
      void
      release(const std::string &dir);

      /**
       * From now on record in @p dir's manifest every file note()d inside
       * it; with @p append the paths already listed are kept (a restart),
       * otherwise the manifest starts empty.
       */
      void
      open(const std::string &dir, const bool append);

      /** Stop recording into @p dir's manifest. */
      void
      close(const std::string &dir);

      /** Record @p file (a path) in the manifest of the open output folder
       *  that holds it; files outside every open folder are ignored. */
      void
      note(const std::string &file);

      /** The paths @p dir's manifest lists (empty if it has none). */
      std::vector<std::string>
      read(const std::string &dir);

      /** Whether @p dir has a manifest. */
      bool
      exists(const std::string &dir);

      /**
       * Remove what @p dir's manifest lists: each listed file, then each
       * folder that held one and is empty now, then the manifest.  Paths
       * that leave the folder (absolute or with "..") are never touched.
       * Returns the number of files removed.
       */
      std::size_t
      remove_listed(const std::string &dir);
    } // namespace Manifest
  }   // namespace Output
} // namespace shatter

#endif
