#include "fala/plots/plot_file.h"

namespace fala::plots {

class PlotFile::Stream : public plstream {
 public:
  void makeCurrent() { set_stream(); }
};

const char* deviceFor(const std::filesystem::path& out) {
  return out.extension() == ".svg" ? "svgcairo" : "pngcairo";
}

PlotFile::PlotFile(const std::filesystem::path& out, const PageOptions& page) : file_(out) {
  stream_ = std::make_unique<Stream>();
  plstream& pls = *stream_;
  pls.sdev(deviceFor(out));
  pls.sfnam(file_.tempPath().c_str());
  pls.spage(0, 0, page.width_px, page.height_px, 0, 0);
  pls.scolbg(255, 255, 255);
  pls.scol0(15, 0, 0, 0);  // black text and axes on white
  if (page.columns > 1 || page.rows > 1) pls.ssub(page.columns, page.rows);
  if (page.beforeInit) page.beforeInit(pls);
  pls.init();
}

PlotFile::~PlotFile() = default;

plstream& PlotFile::stream() {
  // plstream's methods select their stream themselves; the C API draws into
  // the current one, which another PlotFile may have changed.
  stream_->makeCurrent();
  return *stream_;
}

void PlotFile::commit() {
  stream_.reset();  // plend1: the driver writes and closes the file
  file_.commit();
}

}  // namespace fala::plots
