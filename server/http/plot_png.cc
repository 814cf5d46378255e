// RenderPlotPng (plot_png.h).
#include "srblab/http/plot_png.h"

#include "srblab/api/service.h"
#include "srblab/render/render.h"

namespace srblab::server {

std::vector<uint8_t> RenderPlotPng(const std::string& route, const nlohmann::json& result,
                                   const std::string& name) {
  return render::RenderPng(api::BuildPlot(route, result, name));
}

std::vector<uint8_t> RenderReferencePlotPng(const std::string& route, const nlohmann::json& result,
                                            const nlohmann::json& reference) {
  return render::RenderPng(api::BuildReferencePlot(route, result, reference));
}

std::vector<uint8_t> RenderComparePng(const std::vector<api::ComparedRun>& runs,
                                      const api::CompareOptions& options) {
  return render::RenderPng(api::CompareFigure(runs, options));
}

}  // namespace srblab::server
