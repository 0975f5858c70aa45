// The one PLplot wrapper of fala: a plot file written atomically (the
// temporary renamed when complete), its device chosen by the extension
// (".svg" → svgcairo, anything else → pngcairo), its stream made current so
// that PLplot's C calls and the plstream methods both draw into it. Each
// PlotFile owns its own plstream, so two threads may plot at once.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>

#include <plplot/plstream.h>

#include "fala/core/files.h"

namespace fala::plots {

/// "svgcairo" for a ".svg" path, "pngcairo" otherwise.
const char* deviceFor(const std::filesystem::path& out);

struct PageOptions {
  int width_px = 1400;
  int height_px = 900;
  int columns = 1;  ///< subpages across
  int rows = 1;     ///< subpages down
  /// Runs after the page set-up and before the stream is initialised (colour
  /// maps, fonts). Default colours: white background, colour 15 black.
  std::function<void(plstream&)> beforeInit;
};

class PlotFile {
 public:
  /// Opens and initialises the stream on a temporary beside `out`.
  explicit PlotFile(const std::filesystem::path& out, const PageOptions& page = {});
  ~PlotFile();  ///< without commit(): the stream is closed and the temporary removed
  PlotFile(const PlotFile&) = delete;
  PlotFile& operator=(const PlotFile&) = delete;

  /// The stream, made current for PLplot's C API.
  plstream& stream();
  /// Ends the stream (the file is complete) and renames it onto `out`.
  void commit();

 private:
  class Stream;  // plstream, able to make itself current
  AtomicOutput file_;
  std::unique_ptr<Stream> stream_;
};

}  // namespace fala::plots
