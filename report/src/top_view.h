#pragma once
// The report's top view (the paper's Figure 1): the scene from straight above with the orbit's
// band, the subject, the flown spline and the keyframes drawn over it, as SVG.
#include <string>

#include "charts.h"
#include "flypath/assets/path_file.h"
#include "flypath/renderer/render_scene.h"

namespace flypath::report_page {

// With `image`, the scene rendered from above is embedded under the drawing; a scene that does
// not build leaves it out, with a note on stderr unless `quiet`.
std::string topViewSvg(const RenderScene& scene, const PathFile& path, const QualityScale& scale,
                       bool image, bool quiet);

}  // namespace flypath::report_page
