#include "flypath/report/scored_views.h"

#include <algorithm>

#include "flypath/pipeline/evaluate.h"
#include "flypath/scoring/overlay.h"

namespace flypath {

std::vector<ScoredView> scoreViews(const RenderScene& scene, Criterion criterion,
                                   const std::vector<CameraConfig>& configs) {
    const ViewEvaluator evaluator(scene, criterion);
    const std::vector<Evaluation> evaluations = evaluator.evaluate(configs);
    const SceneSettings& settings = scene.settings();
    RenderOptions render = evaluator.renderOptions();
    render.shade = true;         // people see the view in colour, whatever the detector needed
    render.subjectOnly = false;  // and in full
    render.parallel = true;
    std::vector<ScoredView> views;
    ImageBuffers shaded;
    for (std::size_t i = 0; i < configs.size(); ++i) {
        scene.render(poseFromConfig(configs[i], settings.orbit, settings.camera.fovDeg), render,
                     shaded);
        ScoredView view;
        view.config = configs[i];
        view.evaluation = evaluations[i];
        view.width = shaded.width;
        view.height = shaded.height;
        view.overlay = drawOverlay(shaded, evaluations[i].scores, evaluator.scoring()).rgb;
        views.push_back(std::move(view));
    }
    return views;
}

ContactSheet makeContactSheet(const std::vector<ScoredView>& views, int columns, int minWidth) {
    ContactSheet sheet;
    if (views.empty()) return sheet;
    const int viewWidth = views.front().width;
    const int viewHeight = views.front().height;
    const int factor = std::max(1, (minWidth + viewWidth - 1) / std::max(1, viewWidth));
    const int gap = 4;
    columns = std::max(1, std::min<int>(columns, int(views.size())));
    const int rows = (int(views.size()) + columns - 1) / columns;
    const int cellWidth = viewWidth * factor;
    const int cellHeight = viewHeight * factor;
    sheet.width = columns * cellWidth + (columns + 1) * gap;
    sheet.height = rows * cellHeight + (rows + 1) * gap;
    sheet.rgb.assign(std::size_t(sheet.width) * sheet.height * 3, 40);
    for (std::size_t v = 0; v < views.size(); ++v) {
        const ScoredView& view = views[v];
        const int left = gap + int(v % columns) * (cellWidth + gap);
        const int top = gap + int(v / columns) * (cellHeight + gap);
        for (int y = 0; y < cellHeight; ++y) {
            const int sourceRow = std::min(view.height - 1, y / factor);
            for (int x = 0; x < cellWidth; ++x) {
                const int sourceColumn = std::min(view.width - 1, x / factor);
                const std::size_t from = (std::size_t(sourceRow) * view.width + sourceColumn) * 3;
                const std::size_t to = (std::size_t(top + y) * sheet.width + left + x) * 3;
                for (int c = 0; c < 3; ++c) sheet.rgb[to + c] = view.overlay[from + c];
            }
        }
    }
    return sheet;
}

}  // namespace flypath
